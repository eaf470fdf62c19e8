// `sonarslam smooth` end to end on a hand-made simulated log: the rawlog (with its scenario
// and ground truth) and a slam output folder written here, then the command run as a user would.
#include "hand_made_world.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sonarslam/io/rawlog_writer.h>
#include <sonarslam/results/tum.h>
#include <sonarslam/results/records.h>
#include <sonarslam/results/slam_csv.h>
#include <sonarslam/results/map_json.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>

using namespace sonarslam;
using namespace sonarslam::smooth;
using namespace sonarslam::smooth::testing;
namespace fs = std::filesystem;

namespace
{
/// The hand-made room as a scenario: the four walls and the three reflectors as thin poles.
const char* const kScenario = R"([scenario]
name = hand_made_room
seed = 1
start_time = 1700000000
rate_hz = 10
steps = 21
[ring]
layout = uniform
count = 16
radius = 0.2
first_heading_deg = 0
aperture_deg = 22.5
min_range = 0.15
max_range = 10.7
[path]
start = 0 0 0
waypoints = 2 0, 2 2, 0 2, 0 0
laps = 1
speed = 0.2
turn_rate_deg = 20
[wall room]
points = -1 -1, 5 -1, 5 3, -1 3
closed = true
[pole r0]
centre = 1.0 1.0
radius = 0.01
[pole r1]
centre = 3.0 1.2
radius = 0.01
[pole r2]
centre = 2.0 2.5
radius = 0.01
)";

struct CommandResult
{
  int exitCode = -1;
  std::string output;
};

CommandResult runSonarslam(const std::string& arguments)
{
  const std::string command =
      std::string(SONARSLAM_BINARY_DIR) + "/bin/sonarslam " + arguments + " 2>&1";
  CommandResult result;
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), pclose);
  std::array<char, 512> buffer{};
  while (fgets(buffer.data(), buffer.size(), pipe.get())) result.output += buffer.data();
  const int status = pclose(pipe.release());
  result.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

std::shared_ptr<const SonarRing> ring()
{
  std::vector<SonarSensor> sensors;
  for (int i = 0; i < 16; ++i)
  {
    const double heading = degToRad(22.5 * i);
    sensors.push_back({i, {0.2 * std::cos(heading), 0.2 * std::sin(heading), heading}});
  }
  return std::make_shared<SonarRing>(sensors, degToRad(22.5), 0.15, 10.7);
}

nlohmann::json readJson(const fs::path& path)
{
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

/// A run of the square loop (exact odometry, no echoes: the smoother reads no ranges) and
/// the slam folder an EKF would have left: a drifted trajectory, one merged landmark.
struct SlamFolder
{
  fs::path dir, rawlog;
  std::vector<Pose2> truth = squareLoop();

  explicit SlamFolder(const std::string& name, bool withScenario = true)
  {
    dir = fs::path(SONARSLAM_BINARY_DIR) / "smooth_command_test" / name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    rawlog = dir / "run.rawlog";
    std::vector<Step> steps;
    std::vector<results::StampedPose> ekf;
    for (std::size_t i = 0; i < truth.size(); ++i)
    {
      Step step;
      step.index = i;
      step.time = 1700000000.0 + 0.1 * i;
      step.odometry = truth[i];
      step.truth = truth[i];
      step.scan.ring = ring();
      step.scan.ranges.assign(16, std::nullopt);
      steps.push_back(step);
      ekf.push_back({step.time, {truth[i].x + 0.01 * i, truth[i].y, truth[i].phi + degToRad(0.3) * i}});
    }
    ekf[0].pose = truth[0];
    io::RawlogWriteOptions options;
    if (withScenario) options.scenarioText = kScenario;
    io::writeRun(rawlog.string(), steps, options);
    results::writeTum((dir / "ekf.tum").string(), ekf);
    // The EKF's pose covariance: 1 cm and 0.3 degrees sigma at every step, so its error at
    // step i (i cm along x, 0.3 i degrees) has NEES i^2 + i^2.
    std::vector<results::PoseCovariance> covariance;
    for (std::size_t i = 0; i < truth.size(); ++i)
      covariance.push_back({i, steps[i].time, Eigen::Vector3d(1e-4, 1e-4, std::pow(degToRad(0.3), 2)).asDiagonal()});
    results::writePoseCovarianceCsv((dir / "ekf_covariance.csv").string(), covariance);

    std::vector<results::Association> rows = exactObservations(truth, handMadeRoom());
    std::vector<results::Landmark> map;
    std::set<int> seen;
    for (auto& a : rows)
    {
      a.time = steps[a.step].time;
      if (a.type == results::LandmarkType::Point && a.landmarkId == 1 && a.step >= 10) a.landmarkId = 0;
      if (!seen.insert(a.landmarkId).second) continue;
      results::Landmark l;
      l.id = a.landmarkId;
      l.type = a.type;
      l.params = a.type == results::LandmarkType::Point
                     ? Eigen::Vector2d(handMadeRoom().pointReflectors[a.landmarkId].x + 0.05,
                                       handMadeRoom().pointReflectors[a.landmarkId].y)
                     : wallInRobotFrame({0, 0, 0}, handMadeRoom().walls[a.landmarkId - 100]);
      l.covariance = Eigen::Matrix2d::Identity() * 0.01;
      map.push_back(l);
    }
    results::writeAssociationsCsv((dir / "associations.csv").string(), rows);
    results::writeMapJson((dir / "map.json").string(), map);
    std::ofstream(dir / "metrics.json") << R"({"ate_rmse_m":{"ekf":0.2},"steps":21})";
  }

  std::string arguments() const { return "smooth --rawlog " + rawlog.string() + " --slam " + dir.string(); }
};
}  // namespace

TEST(SmoothCommand, WritesTrajectoryMapAndMetricsAndRunsTheOracleOnASimulatedLog)
{
  const SlamFolder folder("full");
  const CommandResult run = runSonarslam(folder.arguments() + " --oracle");
  ASSERT_EQ(run.exitCode, 0) << run.output;

  const auto smoothed = results::readTum((folder.dir / "smoother.tum").string());
  ASSERT_EQ(smoothed.size(), folder.truth.size());
  EXPECT_DOUBLE_EQ(smoothed[0].pose.x, 0.0) << "gauge: first pose is the EKF's";
  ASSERT_TRUE(fs::exists(folder.dir / "smoothed_map.json"));
  // Same landmarks as map.json: three points (1 exists before its rows are merged into 0) and
  // four walls.
  EXPECT_EQ(results::readMapJson((folder.dir / "smoothed_map.json").string()).size(), 7u);
  EXPECT_TRUE(fs::exists(folder.dir / "smoother_config.ini"));

  // The oracle undoes the merge: exact data, true associations -> the truth (see oracle_test).
  const auto oracle = results::readTum((folder.dir / "smoother_oracle.tum").string());
  ASSERT_EQ(oracle.size(), folder.truth.size());
  for (std::size_t i = 0; i < oracle.size(); ++i)
  {
    EXPECT_NEAR(oracle[i].pose.x, folder.truth[i].x, 1e-4) << i;
    EXPECT_NEAR(oracle[i].pose.y, folder.truth[i].y, 1e-4) << i;
  }

  const nlohmann::json metrics = readJson(folder.dir / "metrics.json");
  EXPECT_DOUBLE_EQ(metrics["ate_rmse_m"]["ekf"].get<double>(), 0.2) << "other keys kept";
  EXPECT_EQ(metrics["steps"].get<int>(), 21);
  EXPECT_LE(metrics["smoother"]["final_cost"].get<double>(), metrics["smoother"]["initial_cost"].get<double>());
  EXPECT_GT(metrics["smoother"]["iterations"].get<int>(), 0);
  EXPECT_EQ(metrics["smoother"]["final_pose_covariance"].size(), 3u);
  EXPECT_GT(metrics["smoother_oracle"]["association_errors"].get<int>(), 0);
  EXPECT_LT(metrics["smoother_oracle"]["final_cost"].get<double>(), 1e-6);
  // The truth metrics of both: the oracle's trajectory is the truth (to the solver's precision).
  EXPECT_LT(metrics["ate_rmse_m"]["smoother_oracle"].get<double>(), 1e-6);
  EXPECT_LT(metrics["final_pose_error"]["smoother_oracle"]["x_mm"].get<double>(), 1e-3);
  EXPECT_TRUE(metrics["ate_rmse_m"]["smoother"].is_number());
  EXPECT_TRUE(metrics["rpe_per_m"]["smoother"].is_number());
  EXPECT_TRUE(metrics["final_pose_error"]["smoother"]["theta_deg"].is_number());
  // The errors in the EKF's covariance: the EKF's own mean of 2 i^2 over steps 0-20,
  // 2 x 2870 / 21 = 273.33; the oracle's trajectory is the truth: 0.
  const nlohmann::json& nees = metrics.at("nees").at("in_ekf_covariance");
  EXPECT_NEAR(nees["ekf"].get<double>(), 2.0 * 2870 / 21, 0.01);
  EXPECT_LT(nees["smoother_oracle"].get<double>(), 1e-4);
  EXPECT_TRUE(nees["smoother"].is_number());
  EXPECT_NE(run.output.find("NEES in the EKF's covariance"), std::string::npos) << run.output;
}

TEST(SmoothCommand, AnEkfCovarianceThatDoesNotFitTheRunIsAnErrorNamingTheFile)
{
  // One row short of the run's 21 steps; then a covariance that is not positive definite.
  const SlamFolder folder("bad_covariance");
  std::vector<results::PoseCovariance> rows = results::readPoseCovarianceCsv((folder.dir / "ekf_covariance.csv").string());
  rows.pop_back();
  results::writePoseCovarianceCsv((folder.dir / "ekf_covariance.csv").string(), rows);
  CommandResult run = runSonarslam(folder.arguments());
  EXPECT_NE(run.exitCode, 0);
  EXPECT_NE(run.output.find("ekf_covariance.csv: 20 rows for the run's 21 steps"), std::string::npos) << run.output;

  const SlamFolder singular("singular_covariance");
  rows = results::readPoseCovarianceCsv((singular.dir / "ekf_covariance.csv").string());
  rows[3].covariance(0, 1) = rows[3].covariance(1, 0) = 1.0;  // |correlation| far above 1
  results::writePoseCovarianceCsv((singular.dir / "ekf_covariance.csv").string(), rows);
  run = runSonarslam(singular.arguments());
  EXPECT_NE(run.exitCode, 0);
  EXPECT_NE(run.output.find("ekf_covariance.csv: NEES: the pose covariance is not symmetric positive definite"),
            std::string::npos)
      << run.output;
}

TEST(SmoothCommand, TheCausalOptimumSolvesEachPrefixAndScoresItOnTheSampledSteps)
{
  // [smoother] causal_every_steps = 5 on the 21-step loop: prefixes ending at steps 5, 10, 15
  // and 20. The last prefix is the whole run (the map's walls have no extent, so no right-angle
  // factor differs), so its pose is smoother.tum's last. The oracle's
  // prefixes have exact data with the true associations: the truth at every sample, as the
  // oracle's whole solve is (the test above).
  const SlamFolder folder("causal");
  const fs::path config = folder.dir / "causal.ini";
  std::ofstream(config) << "[smoother]\ncausal_every_steps = 5\n";
  const CommandResult run = runSonarslam(folder.arguments() + " --config " + config.string());
  ASSERT_EQ(run.exitCode, 0) << run.output;
  EXPECT_NE(run.output.find("causal optimum: 4 prefixes solved every 5 steps"), std::string::npos) << run.output;

  const auto causal = results::readTum((folder.dir / "smoother_causal.tum").string());
  const auto smoothed = results::readTum((folder.dir / "smoother.tum").string());
  ASSERT_EQ(causal.size(), 4u);
  for (std::size_t i = 0; i < causal.size(); ++i)
    EXPECT_DOUBLE_EQ(causal[i].time, smoothed[5 * (i + 1)].time) << i;
  EXPECT_NEAR(causal.back().pose.x, smoothed.back().pose.x, 1e-5);
  EXPECT_NEAR(causal.back().pose.y, smoothed.back().pose.y, 1e-5);
  EXPECT_NEAR(causal.back().pose.phi, smoothed.back().pose.phi, 1e-6);
  const auto oracle = results::readTum((folder.dir / "smoother_oracle_causal.tum").string());
  ASSERT_EQ(oracle.size(), 4u);
  for (std::size_t i = 0; i < oracle.size(); ++i)
  {
    EXPECT_NEAR(oracle[i].pose.x, folder.truth[5 * (i + 1)].x, 1e-4) << i;
    EXPECT_NEAR(oracle[i].pose.y, folder.truth[5 * (i + 1)].y, 1e-4) << i;
  }

  const nlohmann::json metrics = readJson(folder.dir / "metrics.json");
  const nlohmann::json& entry = metrics.at("causal_optimum");
  EXPECT_EQ(entry["every_steps"].get<int>(), 5);
  EXPECT_EQ(entry["samples"].get<int>(), 4);
  EXPECT_EQ(entry["converged"].get<int>(), 4);
  EXPECT_LT(entry["ate_rmse_m"]["smoother_oracle_causal"].get<double>(), 1e-4);
  // ekf.tum drifts by 1 cm a step along x: the EKF's ATE over the samples is its own, and each
  // ratio is the EKF's over that estimate's.
  const double ekf = entry["ate_rmse_m"]["ekf"].get<double>();
  EXPECT_GT(ekf, 0.01);
  EXPECT_NEAR(entry["ekf_over"]["smoother_causal"].get<double>(),
              ekf / entry["ate_rmse_m"]["smoother_causal"].get<double>(), 1e-12);
  // The RPE over the pairs of samples 1 m apart (steps 5-10, 10-15, 15-20, each pair 2 m of
  // path): the oracle's prefixes are the truth, so none. ekf.tum's heading is 0.3 degrees a
  // step off, 1.5 degrees at step 5: seen from there the 2 m to step 10 points 1.5 degrees
  // wrong, 2 m x sin(1.5 degrees) = 5.2 cm for that pair alone (more for the later pairs, and
  // its 1 cm a step along x adds to it).
  EXPECT_LT(entry["rpe_per_m"]["smoother_oracle_causal"].get<double>(), 1e-4);
  EXPECT_GT(entry["rpe_per_m"]["ekf"].get<double>(), 0.05);
  EXPECT_TRUE(entry["rpe_per_m"]["smoother_causal"].is_number());
  EXPECT_LT(entry["rpe_per_m"]["odometry"].get<double>(), 1e-9) << "the odometry is the truth here";
  EXPECT_NE(run.output.find("RPE there (drift per metre): odometry 0.0000, EKF "), std::string::npos) << run.output;
  // The errors at the samples in the EKF's covariance there: the EKF's 2 i^2 at steps 5, 10, 15
  // and 20, 2 x (25 + 100 + 225 + 400) / 4 = 375; the oracle's prefixes are the truth: 0.
  EXPECT_NEAR(entry["nees_in_ekf_covariance"]["ekf"].get<double>(), 375.0, 0.05);
  EXPECT_LT(entry["nees_in_ekf_covariance"]["smoother_oracle_causal"].get<double>(), 1e-4);
  EXPECT_NE(run.output.find("; at the causal optimum's steps EKF 375.0"), std::string::npos) << run.output;
  // Off by default: no causal files or entry.
  const SlamFolder plain("causal_off");
  ASSERT_EQ(runSonarslam(plain.arguments()).exitCode, 0);
  EXPECT_FALSE(fs::exists(plain.dir / "smoother_causal.tum"));
  EXPECT_FALSE(readJson(plain.dir / "metrics.json").contains("causal_optimum"));
  // --causal-every overrides the configuration: every 10 steps of 21, prefixes ending at 10 and
  // 20; 0 turns it off although the file asks for it; a negative interval is a usage error.
  const SlamFolder flag("causal_flag");
  ASSERT_EQ(runSonarslam(flag.arguments() + " --causal-every 10").exitCode, 0);
  EXPECT_EQ(results::readTum((flag.dir / "smoother_causal.tum").string()).size(), 2u);
  const SlamFolder zero("causal_zero");
  ASSERT_EQ(runSonarslam(zero.arguments() + " --config " + config.string() + " --causal-every 0").exitCode, 0);
  EXPECT_FALSE(fs::exists(zero.dir / "smoother_causal.tum"));
  const CommandResult negative = runSonarslam(zero.arguments() + " --causal-every -1");
  EXPECT_NE(negative.exitCode, 0);
  EXPECT_NE(negative.output.find("--causal-every"), std::string::npos) << negative.output;
}

TEST(SmoothCommand, OracleRunsOnlyWhenTheLogSupportsItAndIsAskedFor)
{
  const SlamFolder noScenario("no_scenario", false);
  CommandResult run = runSonarslam(noScenario.arguments() + " --oracle");
  EXPECT_EQ(run.exitCode, 2) << run.output;
  EXPECT_NE(run.output.find("scenario"), std::string::npos) << run.output;
  EXPECT_FALSE(fs::exists(noScenario.dir / "smoother.tum")) << "refused before writing anything";

  run = runSonarslam(noScenario.arguments());  // without --oracle: the smoother alone
  ASSERT_EQ(run.exitCode, 0) << run.output;
  EXPECT_TRUE(fs::exists(noScenario.dir / "smoother.tum"));
  EXPECT_FALSE(fs::exists(noScenario.dir / "smoother_oracle.tum"));

  const SlamFolder skipped("skipped");
  run = runSonarslam(skipped.arguments() + " --no-oracle");
  ASSERT_EQ(run.exitCode, 0) << run.output;
  EXPECT_FALSE(fs::exists(skipped.dir / "smoother_oracle.tum"));
  EXPECT_TRUE(readJson(skipped.dir / "metrics.json")["ate_rmse_m"]["smoother"].is_number());
}

TEST(SmoothCommand, BadInputIsAUsageErrorNamingTheProblem)
{
  const SlamFolder folder("bad");
  fs::remove(folder.dir / "map.json");
  CommandResult run = runSonarslam(folder.arguments());
  EXPECT_EQ(run.exitCode, 2) << run.output;
  EXPECT_NE(run.output.find("map.json"), std::string::npos) << run.output;

  const SlamFolder typo("typo");
  std::ofstream(typo.dir / "smoother.ini") << "[smoother]\nlos = huber\n";
  run = runSonarslam(typo.arguments() + " --config " + (typo.dir / "smoother.ini").string());
  EXPECT_EQ(run.exitCode, 2) << run.output;
  EXPECT_NE(run.output.find("los"), std::string::npos) << run.output;

  const SlamFolder shortTrajectory("short");
  std::ofstream(shortTrajectory.dir / "ekf.tum") << "1700000000.0 0 0 0 0 0 0 1\n";
  run = runSonarslam(shortTrajectory.arguments());
  EXPECT_EQ(run.exitCode, 2) << run.output;
  EXPECT_NE(run.output.find("ekf.tum"), std::string::npos) << run.output;
}
