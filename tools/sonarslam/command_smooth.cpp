// sonarslam smooth --rawlog FILE --slam DIR [--config FILE] [--oracle | --no-oracle]
//
// The offline optimum next to the EKF's online estimate: a Ceres batch smoother over every
// pose and landmark of the run, with the EKF's associations, started from the EKF's estimate
// (smooth::smoothSlamFolder does the work; see include/sonarslam/smooth/slam_folder.h).
//
// Reads   DIR/ekf.tum, DIR/map.json, DIR/associations.csv (the slam command's output) and the
//         rawlog's odometry, times and truth; options from --config FILE, else DIR/config.ini
//         (the slam run's effective configuration), else the defaults: [smoother],
//         [smoother_oracle] and the slam stage's [odometry_noise] (the EKF's odometry model).
// Writes  DIR/smoother.tum, DIR/smoothed_map.json, DIR/smoother_config.ini (effective options)
//         and, when the rawlog carries ground truth and its scenario (a simulated log), the
//         oracle: DIR/smoother_oracle.tum and DIR/smoothed_map_oracle.json, the same problem
//         with the true associations. --oracle makes the oracle mandatory (an error when the
//         log cannot support it), --no-oracle skips it.
// Adds to DIR/metrics.json: smoother.{initial_cost, final_cost, iterations, seconds, converged,
//         *_factors, final_pose_covariance}, smoother_oracle.{the same, association_errors,
//         duplicated_landmarks, unmatched_observations, landmarks} and, with truth,
//         final_pose_error.{smoother,smoother_oracle}.{x_mm,y_mm,theta_deg},
//         ate_rmse_m.{...} (after SE(2) alignment) and rpe_per_m.{...} (translational RPE
//         RMSE over 1 m segments).

#include "command.h"

#include <nlohmann/json.hpp>
#include <sonarslam/eval/trajectory_metrics.h>
#include <sonarslam/io/rawlog_reader.h>
#include <sonarslam/smooth/metrics_merge.h>
#include <sonarslam/smooth/slam_folder.h>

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
  bool oracle = false, noOracle = false, allowTruncated = false;
};

/// The trajectory metrics of `name` against the truth, as metrics.json entries.
nlohmann::json trajectoryMetrics(const std::string& name, const std::vector<Pose2>& estimate,
                                 const std::vector<Pose2>& truth)
{
  const eval::FinalPoseError final = eval::finalPoseError(estimate, truth);
  const eval::RelativePoseError rpe = eval::relativePoseError(estimate, truth, 1.0);
  nlohmann::json metrics = {
      {"final_pose_error",
       {{name, {{"x_mm", final.xMm}, {"y_mm", final.yMm}, {"theta_deg", final.thetaDeg}}}}},
      {"ate_rmse_m", {{name, eval::absoluteTrajectoryRmse(estimate, truth)}}}};
  if (rpe.pairs > 0) metrics["rpe_per_m"] = {{name, rpe.translationRmse}};
  return metrics;
}

void printSummary(const std::string& name, const SmootherResult& result)
{
  std::cout << name << ": " << result.poses.size() << " poses, " << result.landmarks.size()
            << " landmarks, " << result.pointFactors << " point and " << result.lineFactors
            << " line observations; cost " << result.summary.initialCost << " -> "
            << result.summary.finalCost << " in " << result.summary.iterations
            << " iterations, " << result.summary.seconds << " s (covariances "
            << result.summary.covarianceSeconds << " s)"
            << (result.summary.converged ? "" : " (NOT converged: " + result.summary.report + ")")
            << "\n";
}

void printOracle(const OracleRun& oracle)
{
  printSummary("oracle", oracle.result);
  std::cout << "oracle: " << oracle.associations.associationErrors << " EKF association errors, "
            << oracle.associations.duplicatedLandmarks << " duplicated EKF landmarks, "
            << oracle.associations.unmatched << " observations of no true feature\n";
}

void runSmooth(const SmoothArguments& args)
{
  if (args.oracle && args.noOracle) throw UsageError("smooth: --oracle and --no-oracle exclude each other");
  const OracleMode mode = args.oracle     ? OracleMode::Required
                          : args.noOracle ? OracleMode::Off
                                          : OracleMode::WhenPossible;
  FolderSmoothing folder;
  try
  {
    const SmoothFolderOptions options = loadSmoothFolderOptions(args.config, args.slamDir);
    io::RawlogReadOptions reading;
    reading.allowTruncated = args.allowTruncated;
    const io::Run run = io::readRun(args.rawlog, reading);
    folder = smoothSlamFolder(run, args.rawlog, args.slamDir, options, mode);
  }
  catch (const io::RawlogError& e)
  {
    throw UsageError(std::string("smooth: ") + e.what());
  }
  catch (const SlamFolderError& e)
  {
    throw UsageError(std::string("smooth: ") + e.what());
  }
  printSummary("smoother", folder.smoother);
  if (folder.oracle) printOracle(*folder.oracle);
  if (!folder.truth) return;

  nlohmann::json metrics = trajectoryMetrics("smoother", folder.smoother.poses, *folder.truth);
  if (folder.oracle)
    metrics.merge_patch(trajectoryMetrics("smoother_oracle", folder.oracle->result.poses, *folder.truth));
  mergeIntoMetricsJson((fs::path(args.slamDir) / "metrics.json").string(), metrics);
  std::cout << "ATE smoother " << metrics["ate_rmse_m"]["smoother"].get<double>() << " m";
  if (folder.oracle) std::cout << ", oracle " << metrics["ate_rmse_m"]["smoother_oracle"].get<double>() << " m";
  std::cout << "\n";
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
  cmd->add_flag("--allow-truncated", args->allowTruncated,
                "Read a truncated rawlog up to its break (as the slam run did) instead of failing");
  cmd->add_flag("--oracle", args->oracle,
                "Require the oracle (true associations); it runs anyway when the log has truth "
                "and its scenario");
  cmd->add_flag("--no-oracle", args->noOracle, "Skip the oracle");
  cmd->callback([args] { runSmooth(*args); });
}};

}  // namespace sonarslam::cli
