// `sonarslam detect` end to end: a simulated rawlog in, features.csv and detection.json out,
// with the keys the issue lists and the figures the library computes; bad input is exit 2.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sonarslam/detect/feature_detector.h>
#include <sonarslam/eval/detection_scoring.h>
#include <sonarslam/io/rawlog_writer.h>
#include <sonarslam/sim/scenario.h>
#include <sonarslam/sim/simulate.h>

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

using namespace sonarslam;
namespace fs = std::filesystem;

namespace
{
const fs::path kBinary = fs::path(SONARSLAM_BINARY_DIR) / "bin" / "sonarslam";
const fs::path kOutput = fs::path(SONARSLAM_BINARY_DIR) / "test_output" / "detect_command";

/// Exit status of the shell command (stdout and stderr to `log`).
int runCommand(const std::string& arguments, const fs::path& log)
{
  const std::string command = kBinary.string() + " " + arguments + " > " + log.string() + " 2>&1";
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string readText(const fs::path& path)
{
  std::stringstream text;
  text << std::ifstream(path).rdbuf();
  return text.str();
}

/// The poles run as a rawlog with its scenario embedded (what `sonarslam simulate` writes).
struct PolesRawlog
{
  sim::Scenario scenario;
  std::vector<Step> steps;
  fs::path path;
};

const PolesRawlog& polesRawlog()
{
  static const PolesRawlog run = [] {
    auto scenario = sim::Scenario::fromFile(std::string(SONARSLAM_SOURCE_DIR) +
                                            "/datasets/scenarios/poles.ini");
    auto steps = sim::simulate(scenario, scenario.defaultSeed());
    fs::create_directories(kOutput);
    const fs::path path = kOutput / "poles.rawlog";
    io::RawlogWriteOptions options;
    options.scenarioText = scenario.text();
    io::writeRun(path.string(), steps, options);
    return PolesRawlog{std::move(scenario), std::move(steps), path};
  }();
  return run;
}
}  // namespace

TEST(DetectCommand, WritesFeaturesAndScoredFiguresWithTheIssuesKeys)
{
  ASSERT_TRUE(fs::exists(kBinary)) << kBinary;
  const auto& run = polesRawlog();
  const fs::path out = kOutput / "default";
  fs::remove_all(out);
  fs::create_directories(out);
  const std::string config = std::string(SONARSLAM_SOURCE_DIR) + "/config/default.ini";
  const fs::path bearingRange = out / "points.rawlog";
  ASSERT_EQ(runCommand("detect --rawlog " + run.path.string() + " --config " + config +
                           " --out " + out.string() + " --export-bearing-range " +
                           bearingRange.string(),
                       kOutput / "default.log"),
            0)
      << readText(kOutput / "default.log");
  // The export itself is checked against kf-slam in kf_slam_interop_test.cpp; here: written.
  EXPECT_GT(fs::file_size(bearingRange), 0u);
  const auto json = nlohmann::json::parse(readText(out / "detection.json"));
  for (const char* key : {"steps_with_feature", "count", "precision", "recall", "rmse_m",
                          "on_wall_fraction"})
    EXPECT_TRUE(json["point"].contains(key)) << "point." << key;
  for (const char* key : {"steps_with_feature", "count", "precision", "angle_rmse_deg",
                          "offset_rmse_m", "endpoint_error_m"})
    EXPECT_TRUE(json["line"].contains(key)) << "line." << key;
  EXPECT_EQ(json["config"]["tbf"]["window_update"], "robot");
  EXPECT_EQ(json["config"]["line_detector"]["fit"], "tangent");

  // The figures are the library's for the same steps (the rawlog keeps ranges as float, so
  // counts may differ by a hair: compare within 1%).
  const auto expected = eval::scoreDetections(
      detect::detectRun(run.steps, detect::DetectorOptions{}), run.steps, run.scenario.world());
  EXPECT_EQ(json["steps"], run.steps.size());
  EXPECT_NEAR(json["point"]["steps_with_feature"].get<double>(), expected.point.stepsWithFeature,
              0.01 * run.steps.size());
  EXPECT_NEAR(json["point"]["precision"].get<double>(), expected.point.precision, 0.01);
  EXPECT_NEAR(json["line"]["precision"].get<double>(), expected.line.precision, 0.01);

  // One CSV row per feature.
  std::ifstream csv(out / "features.csv");
  std::string line;
  std::size_t rows = 0;
  std::getline(csv, line);
  EXPECT_EQ(line.rfind("step,time,type,", 0), 0u);
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, json["point"]["count"].get<std::size_t>() + json["line"]["count"].get<std::size_t>());
}

TEST(DetectCommand, BadConfigIsAUsageErrorNamingTheKey)
{
  ASSERT_TRUE(fs::exists(kBinary)) << kBinary;
  const auto& run = polesRawlog();
  const fs::path config = kOutput / "typo.ini";
  std::ofstream(config) << "[tbf]\ntheta_t_dg = 10\n";
  const fs::path log = kOutput / "typo.log";
  EXPECT_EQ(runCommand("detect --rawlog " + run.path.string() + " --config " + config.string() +
                           " --out " + (kOutput / "typo").string(),
                       log),
            2);
  EXPECT_NE(readText(log).find("theta_t_dg"), std::string::npos) << readText(log);
  EXPECT_FALSE(fs::exists(kOutput / "typo" / "detection.json"));

  EXPECT_EQ(runCommand("detect --rawlog " + run.path.string() + " --config " +
                           (kOutput / "missing.ini").string() + " --out " +
                           (kOutput / "missing").string(),
                       log),
            2);
  EXPECT_NE(readText(log).find("missing.ini"), std::string::npos) << readText(log);
}

TEST(DetectCommand, CorruptRawlogIsAUsageError)
{
  ASSERT_TRUE(fs::exists(kBinary)) << kBinary;
  fs::create_directories(kOutput);
  const fs::path broken = kOutput / "broken.rawlog";
  std::ofstream(broken) << "not a rawlog";
  const fs::path log = kOutput / "broken.log";
  EXPECT_EQ(runCommand("detect --rawlog " + broken.string() + " --out " +
                           (kOutput / "broken").string(),
                       log),
            2);
  EXPECT_NE(readText(log).find("broken.rawlog"), std::string::npos) << readText(log);
}

TEST(DetectCommand, RingTimingThatDoesNotMatchTheRingIsAUsageErrorNamingTheKey)
{
  // poles has a 16-sonar ring with ids 0..15: a ping order naming id 99 cannot be its schedule.
  ASSERT_TRUE(fs::exists(kBinary)) << kBinary;
  const auto& run = polesRawlog();
  const fs::path config = kOutput / "timing.ini";
  std::ofstream(config) << "[ring_timing]\nfiring = sequential\nping_order = 0 1 2 99\n";
  const fs::path log = kOutput / "timing.log";
  EXPECT_EQ(runCommand("detect --rawlog " + run.path.string() + " --config " + config.string() +
                           " --out " + (kOutput / "timing").string(),
                       log),
            2);
  const std::string text = readText(log);
  EXPECT_NE(text.find("timing.ini [ring_timing] ping_order: sensor id 99 is not in the ring"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("poles.rawlog"), std::string::npos) << text;
  EXPECT_FALSE(fs::exists(kOutput / "timing" / "detection.json"));
}

TEST(DetectCommand, TimestampsGoingBackwardsAndOdometryGapsAreUsageErrors)
{
  ASSERT_TRUE(fs::exists(kBinary)) << kBinary;
  const auto& poles = polesRawlog();
  // Step 100 stamped before step 99: the reader names the rawlog entry.
  std::vector<Step> backwards = poles.steps;
  backwards[100].time = backwards[99].time - 0.05;
  const fs::path backwardsLog = kOutput / "backwards.rawlog";
  io::writeRun(backwardsLog.string(), backwards, io::RawlogWriteOptions{});
  const fs::path log = kOutput / "backwards.log";
  EXPECT_EQ(runCommand("detect --rawlog " + backwardsLog.string() + " --out " +
                           (kOutput / "backwards").string(),
                       log),
            2);
  std::string text = readText(log);
  EXPECT_NE(text.find("backwards.rawlog: entry"), std::string::npos) << text;
  EXPECT_NE(text.find("timestamps go backwards"), std::string::npos) << text;
  EXPECT_FALSE(fs::exists(kOutput / "backwards" / "detection.json"));

  // A 3 s silence after step 200 with a ring that fires sequentially: readings fired inside
  // it cannot be placed (max_odometry_gap_s = 1).
  std::vector<Step> gapped = poles.steps;
  for (std::size_t k = 201; k < gapped.size(); ++k) gapped[k].time += 3.0;
  const fs::path gappedLog = kOutput / "gapped.rawlog";
  io::writeRun(gappedLog.string(), gapped, io::RawlogWriteOptions{});
  const fs::path config = kOutput / "sequential.ini";
  std::ofstream(config) << "[ring_timing]\nfiring = sequential\nping_period_s = 0.04\n";
  EXPECT_EQ(runCommand("detect --rawlog " + gappedLog.string() + " --config " + config.string() +
                           " --out " + (kOutput / "gapped").string(),
                       log),
            2);
  text = readText(log);
  EXPECT_NE(text.find("gapped.rawlog: step 201"), std::string::npos) << text;
  EXPECT_NE(text.find("odometry gap"), std::string::npos) << text;
  EXPECT_FALSE(fs::exists(kOutput / "gapped" / "detection.json"));
}
