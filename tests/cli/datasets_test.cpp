#include "cli_runner.h"

#include <gtest/gtest.h>
#include <sonarslam/io/rawlog_reader.h>

#include <filesystem>

using namespace sonarslam;
using namespace sonarslam::test_support;

namespace
{
class DatasetsRegenerate : public ::testing::TestWithParam<std::string>
{
};

void expectIdenticalSteps(const std::vector<Step>& committed, const std::vector<Step>& fresh)
{
  ASSERT_EQ(committed.size(), fresh.size());
  for (std::size_t k = 0; k < committed.size(); ++k)
  {
    const Step &a = committed[k], &b = fresh[k];
    // Same seed, same code: the same numbers bit for bit (both went through float storage).
    ASSERT_EQ(a.time, b.time) << "step " << k;
    ASSERT_EQ(a.odometry.x, b.odometry.x) << "step " << k;
    ASSERT_EQ(a.odometry.phi, b.odometry.phi) << "step " << k;
    ASSERT_EQ(a.truth->x, b.truth->x) << "step " << k;
    ASSERT_EQ(a.scan.ranges, b.scan.ranges) << "step " << k;
  }
}
}  // namespace

TEST_P(DatasetsRegenerate, CommittedRawlogIsWhatItsScenarioAndSeedProduce)
{
  const std::string name = GetParam();
  const auto committed = sourcePath("datasets/" + name + ".rawlog");
  ASSERT_TRUE(std::filesystem::exists(committed)) << committed << " (run tools/make_datasets.sh)";
  const auto fresh = freshFolder("regen_" + name) + "/" + name + ".rawlog";
  const auto result = runSonarslam("simulate --scenario " +
                                   sourcePath("datasets/scenarios/" + name + ".ini") +
                                   " --out " + fresh);
  ASSERT_EQ(result.exitCode, 0) << result.output;
  const io::Run a = io::readRun(committed), b = io::readRun(fresh);
  expectIdenticalSteps(a.steps, b.steps);
  EXPECT_EQ(a.summary.scenarioText, b.summary.scenarioText);
  // MRPT's own rawlog-edit reads every committed log (a real client, not our reader).
  EXPECT_EQ(runShell("rawlog-edit --info -i " + committed).exitCode, 0);
}

INSTANTIATE_TEST_SUITE_P(EveryScenario, DatasetsRegenerate,
                         ::testing::Values("poles", "home_like", "pioneer_corridor",
                                           "pioneer_office", "hall", "office"));

TEST(CliSimulate, ActionSensoryFrameFormatAndSeedOverride)
{
  const auto folder = freshFolder("simulate_sf");
  const auto scenario = sourcePath("datasets/scenarios/poles.ini");
  ASSERT_EQ(runSonarslam("simulate --scenario " + scenario + " --format sf --seed 7 --out " +
                         folder + "/a.rawlog").exitCode, 0);
  ASSERT_EQ(runSonarslam("simulate --scenario " + scenario + " --seed 8 --out " + folder +
                         "/b.rawlog").exitCode, 0);
  const io::Run a = io::readRun(folder + "/a.rawlog"), b = io::readRun(folder + "/b.rawlog");
  EXPECT_EQ(a.summary.format, "action-sensoryframe");
  EXPECT_EQ(b.summary.format, "observations");
  ASSERT_EQ(a.steps.size(), b.steps.size());
  // Another seed, other noise: some range differs.
  bool differs = false;
  for (std::size_t k = 0; k < a.steps.size() && !differs; ++k)
    differs = a.steps[k].scan.ranges != b.steps[k].scan.ranges;
  EXPECT_TRUE(differs);
}

TEST(CliSimulate, ScenarioWithATypoIsAClearError)
{
  const auto folder = freshFolder("simulate_typo");
  runShell("sed 's/^rate_hz/rate_hzz/' " + sourcePath("datasets/scenarios/poles.ini") + " > " +
           folder + "/typo.ini");
  const auto result = runSonarslam("simulate --scenario " + folder + "/typo.ini --out " + folder +
                                   "/x.rawlog");
  EXPECT_NE(result.exitCode, 0);
  EXPECT_NE(result.output.find("rate_hzz"), std::string::npos) << result.output;
  EXPECT_FALSE(std::filesystem::exists(folder + "/x.rawlog"));  // nothing half-written
}
