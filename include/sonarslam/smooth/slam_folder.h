#pragma once
/// Smoothing a slam output folder: read the EKF's files, run the smoother (and, on a simulated
/// log, the oracle), write the results next to them. What `sonarslam smooth` does, as a library
/// call so that other programs (`sonarslam run`) do the same.

#include <sonarslam/io/rawlog_reader.h>
#include <sonarslam/results/metrics.h>
#include <sonarslam/results/records.h>
#include <sonarslam/slam/odometry_noise_options.h>
#include <sonarslam/smooth/oracle_association.h>
#include <sonarslam/smooth/smoother.h>

#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace sonarslam::smooth
{
/// Bad input to smoothing a folder: a missing or malformed file, options that do not load,
/// files that do not belong together. The message names the file and the problem.
struct SlamFolderError : std::runtime_error
{
  using std::runtime_error::runtime_error;
};

/// Every option smoothing a folder reads.
struct SmoothFolderOptions
{
  SmootherOptions smoother;
  OracleOptions oracle;
  /// The EKF's odometry model (the slam stage's section): both estimators weigh odometry alike.
  slam::OdometryNoiseOptions odometryNoise;
  std::string source = "(defaults)";  ///< The file they were read from.
};

/// Reads `[smoother]`, `[smoother_oracle]` and `[odometry_noise]` from `configPath`; when it
/// is empty, from `slamDir`/config.ini (the slam run's effective configuration) if that exists;
/// otherwise keeps the defaults. Throws SlamFolderError for a missing file or a ConfigError.
SmoothFolderOptions loadSmoothFolderOptions(const std::string& configPath, const std::string& slamDir);

/// Whether to run the oracle (the same problem with the true associations).
enum class OracleMode
{
  WhenPossible,  ///< When the log has ground truth at every step and its scenario embedded.
  Required,      ///< As WhenPossible, but a log that cannot support it is a SlamFolderError.
  Off
};

/// The oracle's solve and how it relabelled the EKF's observations and readings.
struct OracleRun
{
  SmootherResult result;
  OracleAssociations associations;
  OracleReadings readings;
};

/// What smoothing a folder produced.
struct FolderSmoothing
{
  SmootherResult smoother;
  std::optional<OracleRun> oracle;
  std::optional<std::vector<Pose2>> truth;  ///< Every step's true pose, when the log has them.
  /// With [smoother] causal_every_steps: the causal optimum with the EKF's associations, and
  /// with the oracle's.
  std::optional<CausalOptimum> causal, causalOracle;
};

/// What the smoother starts from: the EKF's trajectory (one pose per step, as ekf.tum holds
/// it), its map and its associations.
struct EkfOutput
{
  std::vector<results::StampedPose> trajectory;
  std::vector<results::Landmark> map;
  std::vector<results::Association> associations;
  std::string trajectoryName = "ekf.tum";  ///< Names the trajectory in errors.
  /// The raw readings that updated landmarks (readings.csv; none in folders of runs before
  /// it, or with features only).
  std::vector<results::ReadingUpdate> readings;
  /// The EKF's robot pose covariance per step (ekf_covariance.csv; none in folders of runs
  /// before it). With truth, the smoother's errors are also measured in it.
  std::vector<results::PoseCovariance> covariance;
};

/// Reads `slamDir`/{ekf.tum, map.json, associations.csv} and, when present, readings.csv,
/// ekf_covariance.csv and merges.csv (the merges relabel the associations and readings); throws SlamFolderError
/// naming a missing or malformed file.
EkfOutput readEkfOutput(const std::string& slamDir);

/// The problem smoothEkfOutput solves: the run's odometry, the EKF's estimate as the start,
/// its map, associations and readings, with a landmark's readings in place of its features
/// (useReadingsInPlaceOfFeatures; how many associations that dropped in `featuresReplaced`).
/// Throws SlamFolderError for files that do not belong to the run.
SmootherInput smootherInputOf(const io::Run& run, const EkfOutput& ekf,
                              const SmoothFolderOptions& options,
                              std::size_t* featuresReplaced = nullptr);

/// Smooths with the EKF's associations and readings (smooth::useReadingsInPlaceOfFeatures
/// chooses which features stay) from the EKF's estimate, and writes `outDir`/
/// {smoother.tum, smoothed_map.json, smoother_config.ini}; with the oracle also
/// smoother_oracle.tum and smoothed_map_oracle.json. Adds to `metrics` the solver entries
/// `smoother` and `smoother_oracle` (costs, iterations, seconds, factor counts, final pose
/// covariance, the range scale error k with readings; the oracle's association audit) and, when the log has truth, the trajectory
/// figures of both (results::Metrics::setTrajectory). With [smoother] causal_every_steps also
/// the causal optimum (smoothCausally) of both problems: smoother_causal.tum (and
/// smoother_oracle_causal.tum), one pose per sampled step, the entry `causal_optimum` (the
/// steps, seconds, converged solves and, with truth, the ATE over the sampled steps of the EKF,
/// the smoother, the causal optimum and the oracle's two, with the EKF's ratio to each).
/// `progress` is told each prefix solve (done, of all). `run` is the rawlog the slam run read;
/// `rawlogName` names it in errors. Throws SlamFolderError for bad input.
FolderSmoothing smoothEkfOutput(const io::Run& run, const std::string& rawlogName,
                                const EkfOutput& ekf, const std::string& outDir,
                                const SmoothFolderOptions& options, OracleMode oracleMode,
                                results::Metrics& metrics,
                                const std::function<void(std::size_t, std::size_t)>& progress = {});

/// readEkfOutput(slamDir), smoothEkfOutput into the same folder, and its metrics merged into
/// `slamDir`/metrics.json: what `sonarslam smooth` does.
FolderSmoothing smoothSlamFolder(const io::Run& run, const std::string& rawlogName,
                                 const std::string& slamDir, const SmoothFolderOptions& options,
                                 OracleMode oracleMode = OracleMode::WhenPossible);

}  // namespace sonarslam::smooth
