#include "cli_runner.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

using namespace sonarslam::test_support;

namespace
{
const std::string kRealLog =
    std::string(SONARSLAM_SHARED_DIR) + "/datasets/real/udacity-robond-8sonar";
}

TEST(CliImportText, ConvertsTheRealUdacityLogAndInfoDescribesIt)
{
  if (!std::filesystem::exists(kRealLog)) GTEST_SKIP() << "no real log at " << kRealLog;
  const auto out = freshFolder("import") + "/udacity.rawlog";
  const auto imported = runSonarslam("import-text --ranges " + kRealLog + "/measurement.txt --poses " +
                                     kRealLog + "/poses.txt --format " +
                                     sourcePath("config/udacity_robond_8sonar.ini") + " --out " + out);
  ASSERT_EQ(imported.exitCode, 0) << imported.output;
  // 413 rows of 8 ranges (the log's README).
  EXPECT_NE(imported.output.find("wrote 413 steps of 8 sonars"), std::string::npos)
      << imported.output;
  // The format file also holds the log's run settings ([tbf], [slam]), which the rawlog does not
  // carry: the import says to pass it as --config (without it the auto defaults find 6 points and
  // 9 lines here, with it 5 and 9).
  EXPECT_NE(imported.output.find("also holds run settings ([slam], [tbf]): give it to detect, "
                                 "slam and run as --config"),
            std::string::npos)
      << imported.output;
  const auto info = runSonarslam("info --json " + out);
  ASSERT_EQ(info.exitCode, 0) << info.output;
  EXPECT_NE(info.output.find("\"steps\": 413"), std::string::npos) << info.output;
  EXPECT_NE(info.output.find("\"ground_truth\": false"), std::string::npos) << info.output;
  // MRPT's own tool reads the converted log too.
  EXPECT_EQ(runShell("rawlog-edit --info -i " + out).exitCode, 0);
}

TEST(CliInfo, MissingAndCorruptFilesAreClearErrors)
{
  const auto missing = runSonarslam("info /nonexistent.rawlog");
  EXPECT_NE(missing.exitCode, 0);
  EXPECT_NE(missing.output.find("/nonexistent.rawlog"), std::string::npos) << missing.output;
  const auto garbage = freshFolder("garbage") + "/garbage.rawlog";
  runShell("echo 'not a rawlog' > " + garbage);
  const auto corrupt = runSonarslam("info " + garbage);
  EXPECT_NE(corrupt.exitCode, 0);
  EXPECT_NE(corrupt.output.find(garbage), std::string::npos) << corrupt.output;
  EXPECT_EQ(corrupt.output.find("terminate"), std::string::npos) << "crashed: " << corrupt.output;
}

TEST(CliHelp, EveryCommandHasHelp)
{
  const auto help = runSonarslam("--help");
  ASSERT_EQ(help.exitCode, 0);
  for (const std::string command : {"info", "import-text"})
  {
    EXPECT_NE(help.output.find(command), std::string::npos) << command;
    EXPECT_EQ(runSonarslam(command + " --help").exitCode, 0) << command;
  }
}

TEST(CliHelp, AWrongCommandLineExitsWithTwoAsBadInputDoes)
{
  // CLI11 has codes of its own (105 for a failed check such as a missing file, 106 for an
  // unknown option); the program gives every wrong command line the 2 of a bad input file,
  // with CLI11's message naming the option, and --help stays 0.
  const auto unknown = runSonarslam("slam --rawlog " + sourcePath("datasets/poles.rawlog") +
                                    " --out /tmp/never --bogus");
  EXPECT_EQ(unknown.exitCode, 2) << unknown.output;
  EXPECT_NE(unknown.output.find("--bogus"), std::string::npos) << unknown.output;
  const auto missing = runSonarslam("slam --rawlog /nonexistent.rawlog --out /tmp/never");
  EXPECT_EQ(missing.exitCode, 2) << missing.output;
  EXPECT_NE(missing.output.find("/nonexistent.rawlog"), std::string::npos) << missing.output;
  const auto word = runSonarslam("calibrate --rawlog " + sourcePath("datasets/poles.rawlog") + " --growth sqrt");
  EXPECT_EQ(word.exitCode, 2) << word.output;
  EXPECT_NE(word.output.find("sqrt"), std::string::npos) << word.output;
  EXPECT_EQ(runSonarslam("slam --help").exitCode, 0);
  EXPECT_EQ(runSonarslam("").exitCode, 2);  // no command
}

TEST(CliInfo, ReportsTheOdometrysMedianIncrement)
{
  // home_like drives at 0.15 m/s and turns in place at 15 deg/s, logged at 10 Hz: 15 mm and
  // 1.5 degrees a step (its odometry's wheel scale errors are 0.5 % at most: 2 % bounds).
  const auto info = runSonarslam("info --json " + sourcePath("datasets/home_like.rawlog"));
  ASSERT_EQ(info.exitCode, 0) << info.output;
  const auto json = nlohmann::json::parse(info.output);
  EXPECT_NEAR(json["odometry_step_median_m"].get<double>(), 0.015, 0.0003);
  EXPECT_NEAR(json["odometry_turn_step_median_deg"].get<double>(), 1.5, 0.03);
  const auto text = runSonarslam("info " + sourcePath("datasets/home_like.rawlog"));
  // The text gives it in millimetres.
  const auto line = text.output.find("odometry steps:  median ");
  ASSERT_NE(line, std::string::npos) << text.output;
  EXPECT_NEAR(std::stod(text.output.substr(line + 24)), 15.0, 0.3) << text.output;
  EXPECT_NE(text.output.find(" mm driven", line), std::string::npos) << text.output;
}

TEST(CliInfo, ReportsTheValuesADriverRepeated)
{
  // pioneer_office fires its 8 sonars one every 40 ms (a 0.32 s cycle) and publishes at 10 Hz:
  // a sonar has a new ping in at most 0.1 / 0.32 of the scans, so at least 69 % of the values
  // repeat the previous scan's; no-echo pings that follow no-echo pings look the same (31 %
  // of the values are no echo), so the measured 77.5 % must lie in [0.69, 0.85]. poles fires
  // at once with noisy ranges: only its no-echo values repeat (a few percent).
  const auto office = runSonarslam("info " + sourcePath("datasets/pioneer_office.rawlog"));
  ASSERT_EQ(office.exitCode, 0) << office.output;
  const auto at = office.output.find("repeated values: ");
  ASSERT_NE(at, std::string::npos) << office.output;
  const double percent = std::stod(office.output.substr(at + 17));
  EXPECT_GE(percent, 69.0);
  EXPECT_LE(percent, 85.0);
  EXPECT_NE(office.output.find("repeated_readings = drop"), std::string::npos);
  const auto poles = runSonarslam("info " + sourcePath("datasets/poles.rawlog"));
  EXPECT_EQ(poles.output.find("repeated_readings = drop"), std::string::npos) << poles.output;
}

TEST(CliImportText, RealUdacityLogMakesLandmarksWithoutAConfig)
{
  // The real log (8 sonars, 4.7 Hz, 46 % of the echoes new per publish) run as a new user
  // would, without --config. Before the auto settings: 0 points and 2 lines; with the log's
  // own file (config/udacity_robond_8sonar.ini: 40 window slots, theta_t 30, 2 confirmations,
  // 100 steps): 5 points and 5 lines (walls updated by readings; 8-9 pieces with line features).
  // Auto gives 5 points and 5 lines; the bounds: at least 3 points and 3 lines (within 2 of the
  // configured run) and at most 10 points (twice the configured run's: more would be a flood
  // of false points from a window too long).
  if (!std::filesystem::exists(kRealLog)) GTEST_SKIP() << "no real log at " << kRealLog;
  const auto dir = freshFolder("import_auto");
  ASSERT_EQ(runSonarslam("import-text --ranges " + kRealLog + "/measurement.txt --poses " + kRealLog +
                         "/poses.txt --format " + sourcePath("config/udacity_robond_8sonar.ini") +
                         " --out " + dir + "/u.rawlog")
                .exitCode,
            0);
  const auto run = runSonarslam("run " + dir + "/u.rawlog --out " + dir + "/run");
  ASSERT_EQ(run.exitCode, 0) << run.output;
  std::ifstream in(dir + "/run/metrics.json");
  const auto metrics = nlohmann::json::parse(in);
  const int points = metrics["landmarks"]["points"].get<int>();
  const int lines = metrics["landmarks"]["lines"].get<int>();
  EXPECT_GE(points, 3) << run.output;
  EXPECT_LE(points, 10) << run.output;
  EXPECT_GE(lines, 3) << run.output;
}
