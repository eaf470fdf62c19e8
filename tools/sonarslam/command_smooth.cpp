// sonarslam smooth --rawlog FILE --slam DIR [--config FILE] [--oracle | --no-oracle]
//                  [--causal-every N]
//
// The offline optimum next to the EKF's online estimate: a Ceres batch smoother over every
// pose and landmark of the run, with the EKF's associations, started from the EKF's estimate
// (pipeline::smoothStage over smooth::smoothEkfOutput does the work; see
// include/sonarslam/smooth/slam_folder.h).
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
//         *_factors, final_pose_covariance, with readings range_scale_error, with
//         [smoother] estimate_odometry_bias turn_scale_error and heading_drift_rad_per_m},
//         smoother_oracle.{the same, association_errors,
//         duplicated_landmarks, unmatched_observations, landmarks} and, with truth,
//         final_pose_error.{smoother,smoother_oracle}.{x_mm,y_mm,theta_deg},
//         ate_rmse_m.{...} (after SE(2) alignment), rpe_per_m.{...} and rpe_rot_deg_per_m.{...}
//         (translational and rotational RPE RMSE over 1 m segments; results::Metrics).
//         With [smoother] causal_every_steps N (or --causal-every N): DIR/smoother_causal.tum (and
//         smoother_oracle_causal.tum), the pose the smoother on the measurements up to every
//         N-th step gives that step, and causal_optimum.{every_steps, samples, seconds,
//         converged, ate_rmse_m.{ekf, smoother, smoother_causal, ...}, ekf_over.{...}}.

#include "command.h"

#include <sonarslam/pipeline/stages.h>

#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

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
  std::optional<int> causalEvery;  ///< --causal-every: [smoother] causal_every_steps for this run.
};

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
  results::Metrics additions;
  try
  {
    SmoothFolderOptions options = pipeline::loadSmoothOptions(args.config, args.slamDir);
    if (args.causalEvery) options.smoother.causalEverySteps = *args.causalEvery;
    const io::Run run = pipeline::readRawlog("smooth", args.rawlog, args.allowTruncated);
    EkfOutput ekf;
    try
    {
      ekf = readEkfOutput(args.slamDir);
    }
    catch (const SlamFolderError& e)
    {
      throw pipeline::InputError(std::string("smooth: ") + e.what());
    }
    folder = pipeline::smoothStage(run, args.rawlog, ekf, args.slamDir, options, mode, additions);
    results::mergeIntoMetricsJson((fs::path(args.slamDir) / "metrics.json").string(), additions.document);
  }
  catch (const pipeline::InputError& e)
  {
    throw UsageError(e.what());
  }
  catch (const results::FormatError& e)  // an existing metrics.json that is not a JSON object
  {
    throw UsageError(std::string("smooth: ") + e.what());
  }
  printSummary("smoother", folder.smoother);
  if (folder.oracle) printOracle(*folder.oracle);
  if (folder.causal)
    std::cout << "causal optimum: " << folder.causal->steps.size() << " prefixes solved every "
              << folder.causal->everySteps << " steps"
              << (folder.causalOracle ? " (and as many with the true associations)" : "") << ", "
              << *additions.number({"causal_optimum", "seconds"}) << " s\n";
  if (!folder.truth) return;
  std::cout << "ATE smoother " << *additions.number({"ate_rmse_m", "smoother"}) << " m";
  if (folder.oracle) std::cout << ", oracle " << *additions.number({"ate_rmse_m", "smoother_oracle"}) << " m";
  std::cout << "\n" << pipeline::causalOptimumText(additions) << pipeline::optimumNeesText(additions);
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
  cmd->add_option("--causal-every", args->causalEvery,
                  "Also the causal optimum: solve the measurements up to every N-th step "
                  "(smoother_causal.tum, metrics causal_optimum); overrides [smoother] "
                  "causal_every_steps, 0 = off")
      ->check(CLI::Range(0, 100000000));
  cmd->callback([args] { runSmooth(*args); });
}};

}  // namespace sonarslam::cli
