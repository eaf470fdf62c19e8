#include "test_steps.h"

#include <gtest/gtest.h>
#include <sonarslam/io/rawlog_reader.h>
#include <sonarslam/io/rawlog_writer.h>

#include <cstdlib>

using namespace sonarslam;
using namespace sonarslam::io;

namespace
{
// Ranges are stored as float in CObservationRange: compare to float precision.
constexpr double kFloatTolerance = 1e-6;

void expectSameSteps(const std::vector<Step>& expected, const std::vector<Step>& actual)
{
  ASSERT_EQ(expected.size(), actual.size());
  for (std::size_t k = 0; k < expected.size(); ++k)
  {
    const Step &e = expected[k], &a = actual[k];
    EXPECT_NEAR(a.time, e.time, 1e-6) << "step " << k;
    EXPECT_NEAR(a.odometry.x, e.odometry.x, 1e-9) << "step " << k;
    EXPECT_NEAR(a.odometry.y, e.odometry.y, 1e-9) << "step " << k;
    EXPECT_NEAR(a.odometry.phi, e.odometry.phi, 1e-9) << "step " << k;
    ASSERT_TRUE(a.truth.has_value());
    EXPECT_NEAR(a.truth->x, e.truth->x, 1e-9);
    EXPECT_NEAR(a.truth->phi, e.truth->phi, 1e-9);
    ASSERT_TRUE(a.scan.ring->sameGeometryAs(*e.scan.ring, kFloatTolerance));
    for (std::size_t i = 0; i < e.scan.ranges.size(); ++i)
    {
      ASSERT_EQ(a.scan.ranges[i].has_value(), e.scan.ranges[i].has_value()) << "sensor " << i;
      if (e.scan.ranges[i]) { EXPECT_NEAR(*a.scan.ranges[i], *e.scan.ranges[i], kFloatTolerance); }
    }
  }
}

class RawlogRoundTrip : public ::testing::TestWithParam<RawlogFormat>
{
};
}  // namespace

TEST_P(RawlogRoundTrip, StepsScenarioAndFormatSurvive)
{
  const auto steps = test_support::straightRun(25);
  RawlogWriteOptions options;
  options.format = GetParam();
  options.scenarioText = "world: {}\n";
  const auto path = test_support::temporaryPath(
      GetParam() == RawlogFormat::Observations ? "obs.rawlog" : "sf.rawlog");
  writeRun(path, steps, options);
  const io::Run run = readRun(path);
  expectSameSteps(steps, run.steps);
  EXPECT_EQ(run.summary.format,
            GetParam() == RawlogFormat::Observations ? "observations" : "action-sensoryframe");
  ASSERT_TRUE(run.summary.scenarioText.has_value());
  EXPECT_EQ(*run.summary.scenarioText, "world: {}\n");
  EXPECT_EQ(run.summary.sensorLabels.at("SONAR"), 25u);
  EXPECT_FALSE(run.summary.truncated);
}

INSTANTIATE_TEST_SUITE_P(BothMrptFormats, RawlogRoundTrip,
                         ::testing::Values(RawlogFormat::Observations,
                                           RawlogFormat::ActionSensoryFrame));

TEST(RawlogMrptClient, RawlogEditReadsWhatWeWrite)
{
  // MRPT's own tool is a real client of our files, not our reader.
  for (const auto format : {RawlogFormat::Observations, RawlogFormat::ActionSensoryFrame})
  {
    RawlogWriteOptions options;
    options.format = format;
    const auto path = test_support::temporaryPath("client.rawlog");
    writeRun(path, test_support::straightRun(10), options);
    const auto report = test_support::temporaryPath("client_info.txt");
    const std::string command = "rawlog-edit --info -i '" + path + "' > '" + report + "' 2>&1";
    ASSERT_EQ(std::system(command.c_str()), 0) << command;
  }
}
