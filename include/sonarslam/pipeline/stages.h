#pragma once
/// The pipeline's stages, one call each: what `sonarslam detect`, `slam`, `smooth` and
/// `report` do. Each takes what an earlier stage produced in memory, so that `sonarslam run`
/// (pipeline::run) reads the rawlog once and runs the detectors once; a subcommand reads from
/// files only what it was not given. Every stage throws pipeline::InputError for bad input.

#include <sonarslam/detect/feature_detector.h>
#include <sonarslam/eval/detection_scoring.h>
#include <sonarslam/io/rawlog_reader.h>
#include <sonarslam/pipeline/pipeline.h>
#include <sonarslam/results/landmark.h>
#include <sonarslam/results/records.h>
#include <sonarslam/slam/mrpt_stock_baseline.h>
#include <sonarslam/slam/odometry_noise_options.h>
#include <sonarslam/slam/output_pose_options.h>
#include <sonarslam/slam/slam_options.h>
#include <sonarslam/slam/slam_run.h>
#include <sonarslam/smooth/slam_folder.h>

#include <nlohmann/json.hpp>

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace sonarslam::pipeline
{
/// Reads a rawlog; a RawlogError becomes InputError("<command>: <its message>").
io::Run readRawlog(const std::string& command, const std::string& path, bool allowTruncated);

// ---- detect -------------------------------------------------------------------------------

/// [tbf], [wall_rejection], [line_detector], [detection_scoring] (and the detectors' other
/// sections), strictly from `configPath`; the defaults when it is empty.
struct DetectOptions
{
  detect::DetectorOptions detectors;
  eval::DetectionScoringOptions scoring;
};
DetectOptions loadDetectOptions(const std::string& configPath);

/// What the detectors found, and detection.json.
struct Detection
{
  std::vector<detect::StepFeatures> features;  ///< One per step.
  nlohmann::json summary;                      ///< detection.json.
  double milliseconds = 0;                     ///< Running the detectors over the steps.
};

/// Runs the detectors over the steps, scores them against the scenario at `scenarioPath` (or
/// the one the rawlog embeds, when empty) and writes outDir/{features.csv, detection.json}.
Detection detectStage(const io::Run& run, const std::string& rawlogPath, const DetectOptions& options,
                      const std::string& scenarioPath, const std::string& outDir);

// ---- slam ---------------------------------------------------------------------------------

/// [tbf], [wall_rejection], [line_detector], [slam], [odometry_noise], [output_pose],
/// [slam_mrpt_baseline].
struct SlamStageOptions
{
  detect::DetectorOptions detectors;
  slam::SlamOptions slam;
  slam::OdometryNoiseOptions odometryNoise;
  slam::OutputPoseOptions outputPose;
  slam::MrptBaselineOptions mrptBaseline;
};
SlamStageOptions loadSlamOptions(const std::string& configPath);

/// Loads the module of MRPT's stock EKF-SLAM peer (slam::loadMrptStockPeer), so that a run
/// asked for the peer fails before any output when it is missing: InputError("<command>: ...",
/// naming the files tried and dlopen()'s reasons).
void requireMrptPeer(const std::string& command);

/// What the EKF-SLAM produced.
struct SlamOutcome
{
  results::Metrics metrics;               ///< metrics.json as slam writes it.
  std::vector<results::Landmark> map;
  /// Every record, when asked for (keepRecords); empty otherwise (they went to the files).
  slam::RecordMemory records;
  std::size_t pointUpdates = 0, lineUpdates = 0;
};

/// Steps that arrive one at a time: a rawlog still being written (`sonarslam slam --follow`,
/// io::RawlogFollower).
class StepSource
{
 public:
  virtual ~StepSource() = default;
  /// The next step, waiting for it if need be; no value once the source has ended. Throws
  /// io::RawlogError for a corrupt entry.
  virtual std::optional<Step> next() = 0;
  /// What the log held (embedded scenario, ...), once next() has returned no value.
  virtual const io::RawlogSummary& summary() const = 0;
};

/// How the slam stage starts and where its steps come from, beyond an empty map and a finished
/// run.
struct SlamStart
{
  /// Start on this map (e.g. an earlier run's map.json, results::readMapJson) instead of an
  /// empty one, in the frame of the rawlog's odometry: the robot starts at its first odometry
  /// pose in the map's frame (SlamRun::startFromMap).
  std::optional<std::vector<results::Landmark>> map;
  std::string mapFile;    ///< Where `map` came from, for metrics.json's start_map and errors.
  bool localize = false;  ///< Keep `map` frozen: localisation only.
  /// When set, the steps come from here as they arrive, and `run` (which must be empty) is not
  /// read; each step's EKF pose is also appended to outDir/ekf_live.tum, flushed per step (the
  /// one file written while running: it stays behind when the run fails later). A step with a
  /// true pose when the first had none, or the other way round, is an InputError.
  StepSource* follow = nullptr;
};

/// Runs the EKF-SLAM (and with `mrptBaseline` MRPT's stock peer, whose module is loaded first:
/// requireMrptPeer) over the steps and writes
/// outDir/{odometry.tum, ekf.tum, output.tum (the navigation output pose, slam::OutputPose),
/// ground_truth.tum (with truth), mrpt_stock.tum (peer),
/// map.json, associations.csv, innovations.csv, merges.csv, readings.csv, ekf_covariance.csv, nees.csv (with truth),
/// config.ini, metrics.json}. The trajectory, association, innovation and covariance rows go
/// to their files as the filter produces them (ekf.tum flushed line by line; every file
/// complete or absent), so a long log keeps none of them in memory unless `keepRecords`.
/// `detection` is the detectors' output of an earlier stage; without it the detectors run here,
/// step by step. `configPath` is recorded in metrics.json. `start`: a start map, followed input.
SlamOutcome slamStage(const io::Run& run, const std::string& rawlogPath, const std::string& configPath,
                      const SlamStageOptions& options, const Detection* detection, bool mrptBaseline,
                      const std::string& outDir, bool keepRecords, const SlamStart& start = SlamStart{});

// ---- smooth -------------------------------------------------------------------------------

/// The smoother (and oracle) of smooth::smoothEkfOutput, its errors as InputError("smooth: ...").
/// Adds its entries to `metrics`; `progress` is told the causal optimum's prefix solves.
smooth::FolderSmoothing smoothStage(const io::Run& run, const std::string& rawlogPath,
                                    const smooth::EkfOutput& ekf, const std::string& outDir,
                                    const smooth::SmoothFolderOptions& options,
                                    smooth::OracleMode oracleMode, results::Metrics& metrics,
                                    const std::function<void(std::size_t, std::size_t)>& progress = {});

/// The smoother's options (smooth::loadSmoothFolderOptions), its errors as InputError.
smooth::SmoothFolderOptions loadSmoothOptions(const std::string& configPath, const std::string& slamDir);

}  // namespace sonarslam::pipeline
