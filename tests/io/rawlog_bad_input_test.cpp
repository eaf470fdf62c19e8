#include "test_steps.h"

#include <gtest/gtest.h>
#include <mrpt/io/CFileGZOutputStream.h>
#include <mrpt/obs/CObservationOdometry.h>
#include <mrpt/obs/CObservationRange.h>
#include <mrpt/serialization/CArchive.h>
#include <sonarslam/core/angle.h>
#include <sonarslam/io/rawlog_reader.h>
#include <sonarslam/io/rawlog_writer.h>

#include <cstring>
#include <filesystem>
#include <functional>
#include <fstream>
#include <limits>
#include <zlib.h>

using namespace sonarslam;
using namespace sonarslam::io;

namespace
{
std::string messageOf(const std::function<void()>& action)
{
  try
  {
    action();
  }
  catch (const RawlogError& e)
  {
    return e.what();
  }
  return "(no RawlogError thrown)";
}

bool contains(const std::string& text, const std::string& part)
{
  return text.find(part) != std::string::npos;
}

/// Writes the uncompressed bytes of a valid log cut short in the middle of an object.
std::string truncatedLog(std::size_t stepsWritten)
{
  const auto whole = test_support::temporaryPath("whole.rawlog");
  RawlogWriteOptions options;
  options.compressionLevel = 0;
  writeRun(whole, test_support::straightRun(stepsWritten), options);
  // Decompress, cut 40 bytes off the end (inside the last object), recompress.
  gzFile in = gzopen(whole.c_str(), "rb");
  std::string bytes;
  char buffer[4096];
  for (int n; (n = gzread(in, buffer, sizeof buffer)) > 0;) bytes.append(buffer, n);
  gzclose(in);
  const auto cut = test_support::temporaryPath("truncated.rawlog");
  gzFile out = gzopen(cut.c_str(), "wb");
  gzwrite(out, bytes.data(), static_cast<unsigned>(bytes.size() - 40));
  gzclose(out);
  return cut;
}

void writeObjects(const std::string& path,
                  const std::vector<mrpt::serialization::CSerializable::Ptr>& objects)
{
  mrpt::io::CFileGZOutputStream file(path);
  auto archive = mrpt::serialization::archiveFrom(file);
  for (const auto& o : objects) archive << *o;
}

mrpt::obs::CObservationRange::Ptr sonar(float range)
{
  auto obs = mrpt::obs::CObservationRange::Create();
  obs->sensorLabel = "SONAR";
  obs->timestamp = mrpt::Clock::fromDouble(5.0);
  for (int i = 0; i < 3; ++i)
  {
    mrpt::obs::CObservationRange::TMeasurement m;
    m.sensorID = static_cast<uint16_t>(i);
    m.sensorPose = mrpt::math::TPose3D(0.1, 0, 0, degToRad(30.0 * i), 0, 0);
    m.sensedDistance = i == 1 ? range : 1.0f;
    obs->sensedData.push_back(m);
  }
  return obs;
}

mrpt::obs::CObservationOdometry::Ptr odometry()
{
  auto obs = mrpt::obs::CObservationOdometry::Create();
  obs->timestamp = mrpt::Clock::fromDouble(5.0);
  return obs;
}
}  // namespace

TEST(RawlogBadInput, MissingFileIsNamed)
{
  const auto message = messageOf([] { readRun("/nonexistent/run.rawlog"); });
  EXPECT_TRUE(contains(message, "/nonexistent/run.rawlog")) << message;
}

TEST(RawlogBadInput, TruncatedLogNamesTheEntryAndCanBeReadUpToTheBreak)
{
  const auto path = truncatedLog(10);
  const auto message = messageOf([&] { readRun(path); });
  EXPECT_TRUE(contains(message, path)) << message;
  EXPECT_TRUE(contains(message, "entry")) << message;
  EXPECT_TRUE(contains(message, "truncated")) << message;
  RawlogReadOptions lenient;
  lenient.allowTruncated = true;
  const io::Run run = readRun(path, lenient);
  EXPECT_TRUE(run.summary.truncated);
  // Each step is odometry, truth, range; the cut falls inside step 9's range observation.
  EXPECT_EQ(run.steps.size(), 9u);
}

TEST(RawlogBadInput, GarbageFileIsAnErrorNotACrash)
{
  const auto path = test_support::temporaryPath("garbage.rawlog");
  std::ofstream(path) << "this is not a rawlog at all, just some text\n";
  const auto message = messageOf([&] { readRun(path); });
  EXPECT_TRUE(contains(message, path)) << message;
}

TEST(RawlogBadInput, LogWithoutSonarSaysSo)
{
  const auto path = test_support::temporaryPath("nosonar.rawlog");
  writeObjects(path, {odometry(), odometry()});
  const auto message = messageOf([&] { readRun(path); });
  EXPECT_TRUE(contains(message, "no CObservationRange")) << message;
}

TEST(RawlogBadInput, NaNAndNegativeRangesNameEntryAndSensor)
{
  for (const float bad : {std::numeric_limits<float>::quiet_NaN(), -1.0f})
  {
    const auto path = test_support::temporaryPath("badrange.rawlog");
    writeObjects(path, {odometry(), sonar(bad)});
    const auto message = messageOf([&] { readRun(path); });
    EXPECT_TRUE(contains(message, "entry 1")) << message;
    EXPECT_TRUE(contains(message, "sonar id 1")) << message;
  }
}

TEST(RawlogBadInput, MissingSensorPosesAreAnError)
{
  auto obs = sonar(1.0f);
  for (auto& m : obs->sensedData) m.sensorPose = mrpt::math::TPose3D();
  const auto path = test_support::temporaryPath("noposes.rawlog");
  writeObjects(path, {odometry(), obs});
  const auto message = messageOf([&] { readRun(path); });
  EXPECT_TRUE(contains(message, "no sensor poses")) << message;
}

TEST(RawlogBadInput, ACorruptedElementCountIsRefusedBeforeItExhaustsMemory)
{
  // The measurement count of one CObservationRange (uint32 after the class name, its version
  // byte and three floats) set to 64 million: MRPT resizes its std::deque of measurements to
  // that count before reading them, which took 4.5 GB and 35 s (measured before the limit).
  // The reader's allocation limit (64 MB per entry for a small file) refuses it at once and
  // names the entry.
  const auto whole = test_support::temporaryPath("count.rawlog");
  RawlogWriteOptions options;
  options.compressionLevel = 0;
  writeRun(whole, test_support::straightRun(5), options);
  gzFile in = gzopen(whole.c_str(), "rb");
  std::string bytes;
  char buffer[4096];
  for (int n; (n = gzread(in, buffer, sizeof buffer)) > 0;) bytes.append(buffer, n);
  gzclose(in);
  const std::string name = "CObservationRange";
  const auto at = bytes.find(name);
  ASSERT_NE(at, std::string::npos);
  const std::size_t count = at + name.size() + 1 + 3 * sizeof(float);
  std::uint32_t stored = 0;
  std::memcpy(&stored, bytes.data() + count, sizeof stored);
  ASSERT_EQ(stored, test_support::straightRun(1).front().scan.ranges.size());  // the layout
  const std::uint32_t huge = 64u << 20;
  std::memcpy(bytes.data() + count, &huge, sizeof huge);
  const auto corrupt = test_support::temporaryPath("huge_count.rawlog");
  std::ofstream(corrupt, std::ios::binary) << bytes;

  const std::string message = messageOf([&] { readRun(corrupt); });
  EXPECT_TRUE(contains(message, "huge_count.rawlog: entry")) << message;
  EXPECT_TRUE(contains(message, "bytes of memory")) << message;
}
