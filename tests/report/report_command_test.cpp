// `sonarslam report` end to end: a hand-made result folder, a simulated rawlog with its
// embedded world, a log without one, and bad input.

#include "cli_runner.h"
#include "result_folder_fixture.h"

#include <sonarslam/io/rawlog_reader.h>
#include <sonarslam/io/rawlog_writer.h>
#include <sonarslam/sim/scenario.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

using namespace sonarslam;
using sonarslam::test_support::runSonarslam;
using sonarslam::test_support::contains;
using sonarslam::test_support::readText;
namespace fs = std::filesystem;

namespace
{

/// The poles scenario (the smallest: 565 steps) simulated into `folder`/poles.rawlog.
std::string simulatedRawlog(const std::string& folder)
{
  const std::string rawlog = folder + "/poles.rawlog";
  const auto result =
      runSonarslam("simulate --scenario " +
                   test_support::sourcePath("datasets/scenarios/poles.ini") + " --out " + rawlog);
  EXPECT_EQ(result.exitCode, 0) << result.output;
  return rawlog;
}
}  // namespace

TEST(ReportCommand, WritesTheReportOfAResultFolder)
{
  const auto dir = test_support::freshReportFolder("command_folder");
  test_support::writeCompleteResultFolder(dir);
  const auto result = runSonarslam("report --slam " + dir);
  ASSERT_EQ(result.exitCode, 0) << result.output;
  for (const char* file :
       {"report.html", "report.md", "scene.3Dscene", "map.png", "trajectories.png",
        "innovations.png", "pose_error.png", "detections.png"})
  {
    EXPECT_TRUE(fs::exists(dir + "/" + file)) << file;
    EXPECT_TRUE(contains(result.output, "wrote " + dir + "/" + file)) << result.output;
  }
  EXPECT_TRUE(contains(readText(dir + "/report.md"), "True world not shown (no --rawlog given)"));
}

// The rawlog of `sonarslam simulate` embeds its scenario: the report shows exactly the walls
// and reflectors the scenario's own world has.
TEST(ReportCommand, SimulatedRawlogBringsItsTrueWorld)
{
  const auto dir = test_support::freshReportFolder("command_simulated");
  test_support::writeCompleteResultFolder(dir);
  const std::string rawlog = simulatedRawlog(dir);
  const auto scenario =
      sim::Scenario::fromFile(test_support::sourcePath("datasets/scenarios/poles.ini"));
  const auto result = runSonarslam("report --slam " + dir + " --rawlog " + rawlog);
  ASSERT_EQ(result.exitCode, 0) << result.output;
  const std::string expected =
      "True world: " + std::to_string(scenario.world().walls().size()) + " walls and " +
      std::to_string(scenario.world().pointReflectors().size()) + " point reflectors";
  EXPECT_TRUE(contains(readText(dir + "/report.md"), expected)) << expected;
}

TEST(ReportCommand, RawlogWithoutScenarioIsReportedAsARealLog)
{
  const auto dir = test_support::freshReportFolder("command_real_log");
  test_support::writeCompleteResultFolder(dir);
  const std::string plain = dir + "/no_scenario.rawlog";
  io::writeRun(plain, io::readRun(simulatedRawlog(dir)).steps);  // the same steps, no scenario
  const auto result = runSonarslam("report --slam " + dir + " --rawlog " + plain);
  ASSERT_EQ(result.exitCode, 0) << result.output;
  EXPECT_TRUE(contains(readText(dir + "/report.md"), "carries no simulator scenario (a real log)"));
}

TEST(ReportCommand, MalformedInputIsAUsageErrorNamingTheFile)
{
  const auto dir = test_support::freshReportFolder("command_malformed");
  test_support::writeCompleteResultFolder(dir);
  test_support::writeFile(dir, "map.json",
                          "{\"format\":\"sonarslam-map\",\"version\":1,\"landmarks\":[{\"id\":\"seven\"}]}");
  const auto result = runSonarslam("report --slam " + dir);
  EXPECT_EQ(result.exitCode, 2) << result.output;
  EXPECT_TRUE(contains(result.output, "map.json: landmarks[0]: 'id' is not an integer"))
      << result.output;
  EXPECT_FALSE(fs::exists(dir + "/report.html"));
}

TEST(ReportCommand, UnreadableRawlogIsAUsageError)
{
  const auto dir = test_support::freshReportFolder("command_bad_rawlog");
  test_support::writeCompleteResultFolder(dir);
  test_support::writeFile(dir, "broken.rawlog", "this is not a rawlog");
  const auto result = runSonarslam("report --slam " + dir + " --rawlog " + dir + "/broken.rawlog");
  EXPECT_EQ(result.exitCode, 2) << result.output;
  EXPECT_TRUE(contains(result.output, "broken.rawlog")) << result.output;
}

TEST(ReportCommand, MissingFolderIsRefusedByTheCommandLine)
{
  const auto result = runSonarslam("report --slam /nonexistent/sonarslam_result");
  EXPECT_NE(result.exitCode, 0);
  EXPECT_TRUE(contains(result.output, "/nonexistent/sonarslam_result")) << result.output;
}
