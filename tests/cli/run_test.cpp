#include "cli_runner.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <zlib.h>

using namespace sonarslam::test_support;

TEST(CliRun, WholePipelineOnPolesWritesEveryStagesOutputs)
{
  const auto out = freshFolder("run") + "/poles";
  const auto result = runSonarslam("run " + sourcePath("datasets/poles.rawlog") + " --config " +
                                   sourcePath("config/default.ini") + " --out " + out);
  ASSERT_EQ(result.exitCode, 0) << result.output;
  // One file of each stage: detect, slam, smooth, report.
  for (const char* file : {"features.csv", "detection.json", "ekf.tum", "map.json",
                           "innovations.csv", "smoother.tum", "report.html", "report.md",
                           "map.png", "scene.3Dscene"})
    EXPECT_TRUE(std::filesystem::exists(out + "/" + file)) << file;
  // features.csv is read by other tools by column name: every row has every column.
  std::ifstream csv(out + "/features.csv");
  std::string header, row;
  std::getline(csv, header);
  const auto columns = std::count(header.begin(), header.end(), ',');
  for (int line = 2; std::getline(csv, row); ++line)
    ASSERT_EQ(std::count(row.begin(), row.end(), ','), columns) << "features.csv:" << line;
  std::ifstream in(out + "/metrics.json");
  const auto metrics = nlohmann::json::parse(in);
  EXPECT_TRUE(metrics["final_pose_error"].contains("ekf"));
  EXPECT_TRUE(metrics["final_pose_error"].contains("smoother"));
  // The smoother starts from the EKF and only descends: its final cost is below its initial.
  EXPECT_LT(metrics["smoother"]["final_cost"].get<double>(),
            metrics["smoother"]["initial_cost"].get<double>());
  // The summary table names each estimate, and the report's path is printed.
  EXPECT_NE(result.output.find("smoother"), std::string::npos) << result.output;
  EXPECT_NE(result.output.find(out + "/report.html"), std::string::npos) << result.output;
}

TEST(CliRun, MissingRawlogIsRefused)
{
  const auto result = runSonarslam("run /nonexistent.rawlog --out " + freshFolder("run_missing"));
  EXPECT_NE(result.exitCode, 0);
  EXPECT_NE(result.output.find("/nonexistent.rawlog"), std::string::npos) << result.output;
}

namespace
{
/// A copy of `source` cut at two thirds of its uncompressed bytes, as a crash mid-recording
/// leaves a log.
std::string truncatedCopy(const std::string& source, const std::string& target)
{
  gzFile in = gzopen(source.c_str(), "rb");
  std::string bytes;
  char buffer[1 << 16];
  for (int n; (n = gzread(in, buffer, sizeof buffer)) > 0;) bytes.append(buffer, n);
  gzclose(in);
  gzFile out = gzopen(target.c_str(), "wb");
  gzwrite(out, bytes.data(), static_cast<unsigned>(bytes.size() * 2 / 3));
  gzclose(out);
  return target;
}
}  // namespace

TEST(CliRun, TruncatedLogFailsClearlyUnlessAllowed)
{
  const auto folder = freshFolder("run_truncated");
  const auto cut = truncatedCopy(sourcePath("datasets/poles.rawlog"), folder + "/cut.rawlog");
  const auto refused = runSonarslam("run " + cut + " --out " + folder + "/refused");
  EXPECT_EQ(refused.exitCode, 2) << refused.output;
  EXPECT_NE(refused.output.find("truncated"), std::string::npos) << refused.output;
  EXPECT_NE(refused.output.find("--allow-truncated"), std::string::npos) << refused.output;
  const auto allowed = runSonarslam("run " + cut + " --allow-truncated --out " + folder + "/ok");
  ASSERT_EQ(allowed.exitCode, 0) << allowed.output;
  std::ifstream in(folder + "/ok/metrics.json");
  const auto metrics = nlohmann::json::parse(in);
  // Two thirds of the 565 steps survive the cut (each step's three objects are about equal).
  EXPECT_GT(metrics["steps"].get<int>(), 300);
  EXPECT_LT(metrics["steps"].get<int>(), 565);
}

namespace
{
nlohmann::json readJson(const std::string& path)
{
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}
}  // namespace

TEST(CliRun, SparseRepeatingRingMakesLandmarksWithoutAConfig)
{
  // pioneer_corridor: a Pioneer's 16 sonars pinged one after another, each value fresh in about
  // one publish in six, and no --config. With the fixed 16-ring values (10 window slots, 3
  // confirmations, 30 steps of age) this run made no point landmark (0 points, 5 lines); the
  // auto settings widen the window to about 10 fresh arcs per sonar (26 slots: a sonar's value is
  // new in about one publish in six, a slot spans about three) and ask 2 sightings within 30 full-ring looks:
  // 12 points. The bound, at least 5 points, is half of that and far above zero. The lines
  // were there before (5) and are not what auto changes: 5 now, the corridor's two walls in
  // pieces (8 before the pieces of the wall through the map origin, y = 0, were recognised in
  // either writing of rho); at least 2, both walls.
  const auto out = freshFolder("run") + "/corridor_auto";
  const auto result = runSonarslam("run " + sourcePath("datasets/pioneer_corridor.rawlog") +
                                   " --out " + out);
  ASSERT_EQ(result.exitCode, 0) << result.output;
  const auto metrics = readJson(out + "/metrics.json");
  EXPECT_GE(metrics["landmarks"]["points"].get<int>(), 5) << metrics["landmarks"];
  EXPECT_GE(metrics["landmarks"]["lines"].get<int>(), 2) << metrics["landmarks"];
  // What auto became is in metrics.json and in what the run prints.
  const auto& resolved = metrics["resolved"];
  EXPECT_GT(resolved["tbf"]["window_size"].get<int>(), 20) << resolved;
  EXPECT_EQ(resolved["slam"]["confirmations"].get<int>(), 2) << resolved;
  EXPECT_NE(result.output.find("[tbf] window_size = auto: "), std::string::npos) << result.output;
  EXPECT_NE(result.output.find("[slam] confirmations = auto: 2"), std::string::npos) << result.output;
}

TEST(CliRun, TwoCornersOfADoorRecessAreNotMergedAsOneCylinder)
{
  // The committed pioneer_corridor log (seed 3) under config/pioneer_p3dx.ini, whose duplicate
  // merge is on. At step 349 two point landmarks stand for the corners of a door recess 0.95 m
  // apart along the wall (x = 8 and x = 8.9); one has a trusted radius fit of 0.01 m with a
  // sigma of 0.3 m (a few sightings of a corner). Taking that sigma as noise along the view
  // direction put the two within the merge gate (0.95 m is about 3 of 0.3 m), and they
  // merged. A radius's sigma counts only for a radius above two of its sigmas, so they stay
  // two: merges.csv has its header and no merge.
  const auto out = freshFolder("run") + "/corridor_merge";
  const auto result = runSonarslam("slam --rawlog " + sourcePath("datasets/pioneer_corridor.rawlog") +
                                   " --config " + sourcePath("config/pioneer_p3dx.ini") + " --out " + out);
  ASSERT_EQ(result.exitCode, 0) << result.output;
  std::ifstream merges(out + "/merges.csv");
  std::string header, row;
  ASSERT_TRUE(std::getline(merges, header));
  EXPECT_EQ(header, "step,time,absorbed_id,into_id");
  EXPECT_FALSE(std::getline(merges, row)) << "a merge: " << row;
}

TEST(CliRun, RingThatFiresAtOnceResolvesAutoToThePapersValues)
{
  // poles: 16 sonars firing at once, every echo new: auto is 10 slots, 3 confirmations, 30 steps.
  const auto out = freshFolder("run") + "/poles_auto";
  const auto result = runSonarslam("detect --rawlog " + sourcePath("datasets/poles.rawlog") +
                                   " --out " + out);
  ASSERT_EQ(result.exitCode, 0) << result.output;
  const auto detection = readJson(out + "/detection.json");
  EXPECT_EQ(detection["resolved"]["tbf"]["window_size"].get<int>(), 10) << detection["resolved"];
  EXPECT_EQ(detection["resolved"]["tbf"]["window_size_max"].get<int>(), 10) << detection["resolved"];
}
