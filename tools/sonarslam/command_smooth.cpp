// sonarslam smooth --rawlog FILE --slam DIR [--config FILE] [--oracle]
//
// The offline optimum next to the EKF's online estimate: a Ceres batch smoother over every
// pose and landmark of the run, with the EKF's associations, started from the EKF's estimate.
//
// Reads   DIR/ekf.tum, DIR/map.json, DIR/associations.csv (the slam command's output) and the
//         rawlog's odometry and times; options from --config FILE, else DIR/config.ini (the
//         slam run's effective configuration), else the defaults: [smoother],
//         [smoother_oracle] and the slam stage's [odometry_noise] (the EKF's odometry model).
// Writes  DIR/smoother.tum, DIR/smoothed_map.json, DIR/smoother_config.ini (effective options)
//         and, when the rawlog carries ground truth and its scenario (a simulated log), the
//         oracle: DIR/smoother_oracle.tum and DIR/smoothed_map_oracle.json, the same problem
//         with the true associations. --oracle makes the oracle mandatory (an error when the
//         log cannot support it). Adds the smoother's entries to DIR/metrics.json.

#include "command.h"

#include <mrpt/config/CConfigFile.h>
#include <mrpt/config/CConfigFileMemory.h>
#include <nlohmann/json.hpp>
#include <sonarslam/core/atomic_file.h>
#include <sonarslam/core/option_reader.h>
#include <sonarslam/eval/trajectory_metrics.h>
#include <sonarslam/io/rawlog_reader.h>
#include <sonarslam/io/tum_writer.h>
#include <sonarslam/slam/odometry_noise_options.h>
#include <sonarslam/sim/scenario.h>
#include <sonarslam/smooth/landmark_map_json.h>
#include <sonarslam/smooth/metrics_merge.h>
#include <sonarslam/smooth/oracle_association.h>
#include <sonarslam/smooth/run_input.h>

#include <filesystem>
#include <iostream>
#include <memory>

namespace sonarslam::cli
{
namespace
{
namespace fs = std::filesystem;
using namespace sonarslam::smooth;

struct SmoothArguments
{
  std::string rawlog, slamDir, config;
  bool oracle = false;
};

/// Every option the smooth command reads.
struct SmoothConfiguration
{
  SmootherOptions smoother;
  OracleOptions oracle;
  slam::OdometryNoiseOptions odometryNoise;  ///< The EKF's model: both weigh odometry alike.
  std::string source = "(defaults)";
};

SmoothConfiguration loadConfiguration(const SmoothArguments& args)
{
  SmoothConfiguration configuration;
  std::string path = args.config;
  if (path.empty() && fs::exists(fs::path(args.slamDir) / "config.ini"))
    path = (fs::path(args.slamDir) / "config.ini").string();
  if (path.empty()) return configuration;
  if (!fs::is_regular_file(path)) throw UsageError("smooth: no configuration file '" + path + "'");
  const mrpt::config::CConfigFile ini(path);
  try
  {
    configuration.smoother.loadFromConfigFile(ini, "smoother");
    configuration.oracle.loadFromConfigFile(ini, "smoother_oracle");
    configuration.odometryNoise.loadFromConfigFile(ini, "odometry_noise");
  }
  catch (const ConfigError& e)
  {
    throw UsageError(std::string("smooth: ") + e.what());
  }
  configuration.source = path;
  return configuration;
}

std::string inputFile(const SmoothArguments& args, const std::string& name)
{
  const fs::path path = fs::path(args.slamDir) / name;
  if (!fs::is_regular_file(path))
    throw UsageError("smooth: " + path.string() +
                     " is missing (run 'sonarslam slam --out " + args.slamDir + "' first)");
  return path.string();
}

/// The true walls and point reflectors of the scenario a simulated rawlog embeds.
TrueFeatures trueFeaturesOf(const sim::World& world)
{
  TrueFeatures features;
  for (const auto& wall : world.walls()) features.walls.push_back({wall.from, wall.to});
  for (const auto& reflector : world.pointReflectors())
    features.pointReflectors.push_back(reflector.position);
  return features;
}

std::optional<std::vector<Pose2>> truePoses(const io::Run& run)
{
  std::vector<Pose2> poses;
  for (const auto& step : run.steps)
  {
    if (!step.truth) return std::nullopt;
    poses.push_back(*step.truth);
  }
  return poses;
}

nlohmann::json summaryJson(const SmootherResult& result)
{
  nlohmann::json summary = {{"initial_cost", result.summary.initialCost},
                            {"final_cost", result.summary.finalCost},
                            {"iterations", result.summary.iterations},
                            {"seconds", result.summary.seconds},
                            {"converged", result.summary.converged},
                            {"odometry_factors", result.odometryFactors},
                            {"point_factors", result.pointFactors},
                            {"line_factors", result.lineFactors}};
  if (result.finalPoseCovariance)
  {
    const Eigen::Matrix3d& c = *result.finalPoseCovariance;
    summary["final_pose_covariance"] = {{c(0, 0), c(0, 1), c(0, 2)},
                                        {c(1, 0), c(1, 1), c(1, 2)},
                                        {c(2, 0), c(2, 1), c(2, 2)}};
  }
  return summary;
}

/// The trajectory metrics of `name` against the truth, as metrics.json keys:
/// final_pose_error.<name>.{x_mm,y_mm,theta_deg}, ate_rmse_m.<name> (after SE(2) alignment)
/// and rpe_per_m.<name> (translational RPE RMSE over 1 m segments, metres per metre).
nlohmann::json trajectoryMetrics(const std::string& name, const std::vector<Pose2>& estimate,
                                 const std::vector<Pose2>& truth)
{
  const eval::FinalPoseError final = eval::finalPoseError(estimate, truth);
  const eval::RelativePoseError rpe = eval::relativePoseError(estimate, truth, 1.0);
  nlohmann::json metrics = {
      {"final_pose_error", {{name, {{"x_mm", final.xMm}, {"y_mm", final.yMm}, {"theta_deg", final.thetaDeg}}}}},
      {"ate_rmse_m", {{name, eval::absoluteTrajectoryRmse(estimate, truth)}}}};
  if (rpe.pairs > 0) metrics["rpe_per_m"] = {{name, rpe.translationRmse}};
  return metrics;
}

void writeResult(const SmoothArguments& args, const io::Run& run, const SmootherResult& result,
                 const std::string& trajectoryName, const std::string& mapName)
{
  io::writeTum((fs::path(args.slamDir) / trajectoryName).string(),
               stampedTrajectory(run.steps, result.poses));
  writeLandmarkMap((fs::path(args.slamDir) / mapName).string(), result.landmarks);
}

void writeEffectiveConfiguration(const SmoothArguments& args, const SmoothConfiguration& configuration)
{
  mrpt::config::CConfigFileMemory ini;
  configuration.smoother.saveToConfigFile(ini, "smoother");
  configuration.oracle.saveToConfigFile(ini, "smoother_oracle");
  configuration.odometryNoise.saveToConfigFile(ini, "odometry_noise");
  std::string text;
  ini.getContent(text);
  writeTextFileAtomically((fs::path(args.slamDir) / "smoother_config.ini").string(),
                          "; effective options of 'sonarslam smooth' (read from " +
                              configuration.source + ")\n" + text);
}

void printSummary(const std::string& name, const SmootherResult& result)
{
  std::cout << name << ": " << result.poses.size() << " poses, " << result.landmarks.size()
            << " landmarks, " << result.pointFactors << " point and " << result.lineFactors
            << " line observations; cost " << result.summary.initialCost << " -> "
            << result.summary.finalCost << " in " << result.summary.iterations
            << " iterations, " << result.summary.seconds << " s"
            << (result.summary.converged ? "" : " (NOT converged: " + result.summary.report + ")")
            << "\n";
}

/// The smoother, with inconsistent input files reported as bad input.
SmootherResult solve(const SmootherInput& input, const SmootherOptions& options)
{
  try
  {
    return smoothRun(input, options);
  }
  catch (const std::invalid_argument& e)
  {
    throw UsageError(std::string("smooth: the slam output is inconsistent: ") + e.what());
  }
}

/// Runs the oracle when the log allows it; returns its metrics entries (empty when skipped).
nlohmann::json runOracle(const SmoothArguments& args, const SmoothConfiguration& configuration,
                         const io::Run& run, const SmootherInput& ekfInput)
{
  const auto truth = truePoses(run);
  if (!truth || !run.summary.scenarioText)
  {
    if (args.oracle)
      throw UsageError("smooth: --oracle needs a simulated rawlog with ground truth at every step "
                       "and its embedded scenario; " + args.rawlog + " has " +
                       (truth ? "no scenario" : "steps without ground truth"));
    return {};
  }
  std::optional<sim::Scenario> scenario;
  try
  {
    scenario = sim::Scenario::fromText(*run.summary.scenarioText, args.rawlog);
  }
  catch (const sim::ScenarioError& e)
  {
    throw UsageError(std::string("smooth: the rawlog's embedded scenario: ") + e.what());
  }
  const OracleAssociations oracle =
      assignTrueAssociations(ekfInput.associations, *truth, ekfInput.initialPoses,
                             trueFeaturesOf(scenario->world()), configuration.oracle);
  SmootherInput input = ekfInput;
  input.associations = oracle.associations;
  input.landmarks = oracle.landmarks;
  const SmootherResult result = solve(input, configuration.smoother);
  writeResult(args, run, result, "smoother_oracle.tum", "smoothed_map_oracle.json");
  printSummary("oracle", result);
  std::cout << "oracle: " << oracle.associationErrors << " EKF association errors, "
            << oracle.duplicatedLandmarks << " duplicated EKF landmarks, " << oracle.unmatched
            << " observations of no true feature\n";
  nlohmann::json entry = summaryJson(result);
  entry["association_errors"] = oracle.associationErrors;
  entry["duplicated_landmarks"] = oracle.duplicatedLandmarks;
  entry["unmatched_observations"] = oracle.unmatched;
  entry["landmarks"] = oracle.landmarks.size();
  nlohmann::json metrics = trajectoryMetrics("smoother_oracle", result.poses, *truth);
  metrics["smoother_oracle"] = entry;
  return metrics;
}

void runSmooth(const SmoothArguments& args)
{
  if (!fs::is_directory(args.slamDir)) throw UsageError("smooth: no folder '" + args.slamDir + "'");
  const SmoothConfiguration configuration = loadConfiguration(args);
  const std::string ekfPath = inputFile(args, "ekf.tum");
  const std::string mapPath = inputFile(args, "map.json");
  const std::string associationsPath = inputFile(args, "associations.csv");

  io::Run run;
  SmootherInput input;
  try
  {
    run = io::readRun(args.rawlog);
    input = makeSmootherInput(run.steps, io::readTum(ekfPath), ekfPath, readLandmarkMap(mapPath),
                              readAssociationsCsv(associationsPath), configuration.odometryNoise.model);
  }
  catch (const std::runtime_error& e)
  {
    throw UsageError(std::string("smooth: ") + e.what());
  }

  const SmootherResult result = solve(input, configuration.smoother);
  writeResult(args, run, result, "smoother.tum", "smoothed_map.json");
  writeEffectiveConfiguration(args, configuration);
  printSummary("smoother", result);

  nlohmann::json metrics = {{"smoother", summaryJson(result)}};
  if (const auto truth = truePoses(run)) metrics.merge_patch(trajectoryMetrics("smoother", result.poses, *truth));
  metrics.merge_patch(runOracle(args, configuration, run, input));
  mergeIntoMetricsJson((fs::path(args.slamDir) / "metrics.json").string(), metrics);
}
}  // namespace

static CommandRegistration reg{"smooth", [](CLI::App& program) {
  auto* cmd = program.add_subcommand(
      "smooth", "Offline optimum: Ceres batch smoother over the poses and landmarks of a slam run");
  auto args = std::make_shared<SmoothArguments>();
  cmd->add_option("--rawlog", args->rawlog, "The rawlog the slam run read")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--slam", args->slamDir, "The slam command's output folder (gets the results)")
      ->required();
  cmd->add_option("--config", args->config,
                  "INI file with [smoother], [smoother_oracle], [odometry_noise] "
                  "(default: DIR/config.ini)");
  cmd->add_flag("--oracle", args->oracle,
                "Require the oracle (true associations); it runs anyway when the log has truth "
                "and its scenario");
  cmd->callback([args] { runSmooth(*args); });
}};

}  // namespace sonarslam::cli
