#include "test_steps.h"

#include <gtest/gtest.h>
#include <mrpt/config/CConfigFile.h>
#include <mrpt/config/CConfigFileMemory.h>
#include <sonarslam/core/angle.h>
#include <sonarslam/core/option_reader.h>
#include <sonarslam/io/text_log_import.h>

#include <filesystem>
#include <fstream>

using namespace sonarslam;

namespace
{
const std::string kRealLog = std::string(SONARSLAM_SHARED_DIR) + "/datasets/real/udacity-robond-8sonar";

io::TextLogFormat udacityFormat()
{
  io::TextLogFormat format;
  format.loadFromConfigFile(mrpt::config::CConfigFile(std::string(SONARSLAM_SOURCE_DIR) +
                                                      "/config/udacity_robond_8sonar.ini"));
  return format;
}
}  // namespace

TEST(TextLogImport, UdacityRealLogCounts)
{
  if (!std::filesystem::exists(kRealLog + "/measurement.txt"))
    GTEST_SKIP() << "real log not found at " << kRealLog;
  const auto steps =
      io::importTextLog(kRealLog + "/measurement.txt", kRealLog + "/poses.txt", udacityFormat());
  // The README of the log: 413 rows of 8 ranges, with the same timestamps in poses.txt.
  ASSERT_EQ(steps.size(), 413u);
  std::size_t readings = 0, echoes = 0;
  for (const auto& s : steps)
  {
    readings += s.scan.ranges.size();
    echoes += s.scan.echoCount();
  }
  EXPECT_EQ(readings, 413u * 8u);
  // 5110 mm (no echo) is about 32% of the readings: the echo fraction is close to 68%.
  const double noEcho = 1.0 - static_cast<double>(echoes) / readings;
  EXPECT_NEAR(noEcho, 0.32, 0.03);
  // Timestamps in ms: the log spans 92837 ms.
  EXPECT_NEAR(steps.back().time - steps.front().time, 92.837, 1e-6);
  // The path reaches x = 16.9 m (README).
  double maxX = 0;
  for (const auto& s : steps) maxX = std::max(maxX, s.odometry.x);
  EXPECT_NEAR(maxX, 16.9, 0.1);
}

TEST(TextLogImport, WrongColumnCountNamesFileAndLine)
{
  const auto ranges = test_support::temporaryPath("ranges.txt");
  const auto poses = test_support::temporaryPath("poses.txt");
  std::ofstream(ranges) << "0 1000 1000 1000\n100 1000 1000\n";
  std::ofstream(poses) << "0 0 0 0\n";
  io::TextLogFormat format;
  format.sensorHeadingsDeg = {-22.5, 0, 22.5};
  try
  {
    io::importTextLog(ranges, poses, format);
    FAIL();
  }
  catch (const std::runtime_error& e)
  {
    EXPECT_NE(std::string(e.what()).find(ranges + ":2"), std::string::npos) << e.what();
  }
}

TEST(TextLogImport, NegativeRangeAndRangeBeforeFirstPoseAreErrors)
{
  const auto ranges = test_support::temporaryPath("ranges2.txt");
  const auto poses = test_support::temporaryPath("poses2.txt");
  io::TextLogFormat format;
  format.sensorHeadingsDeg = {0};
  std::ofstream(ranges) << "10 -5\n";
  std::ofstream(poses) << "0 0 0 0\n";
  EXPECT_THROW(io::importTextLog(ranges, poses, format), std::runtime_error);
  std::ofstream(ranges) << "10 500\n";
  std::ofstream(poses) << "20 0 0 0\n";
  EXPECT_THROW(io::importTextLog(ranges, poses, format), std::runtime_error);
}

TEST(TextLogImport, FormatRejectsUnknownKeysAndMismatchedGeometry)
{
  io::TextLogFormat format;
  EXPECT_THROW(format.loadFromConfigFile(mrpt::config::CConfigFileMemory(
                   "[text_log]\nsensor_headings_deg = 0 10\nrange_unit = 0.001\n")),
               ConfigError);
  EXPECT_THROW(format.loadFromConfigFile(mrpt::config::CConfigFileMemory(
                   "[text_log]\nsensor_headings_deg = 0 10\nsensor_x_m = 0.1\n")),
               ConfigError);
}
