#pragma once
/// A whole EKF-SLAM run over a stream of detected features, with everything it produced.

#include <sonarslam/detect/features.h>
#include <sonarslam/slam/odometry_noise.h>
#include <sonarslam/slam/output_pose.h>
#include <sonarslam/slam/slam_records.h>

#include <memory>
#include <optional>
#include <vector>

namespace sonarslam::slam
{
struct SlamOptions;
class EkfSlamFilter;

/// Totals over a run.
struct SlamCounts
{
  std::size_t steps = 0;
  std::size_t pointUpdates = 0, lineUpdates = 0;
  std::size_t pointsInitialised = 0, linesInitialised = 0;
  std::size_t newWallPiecesJoined = 0;  ///< StepReport::newWallPiecesJoined summed.
  std::size_t pointsOffered = 0, linesOffered = 0;
  std::size_t pointsPaired = 0, linesPaired = 0;
};

/// Receives a run's records as the filter produces them, step by step: a file writer streams
/// them out (`sonarslam slam`), RecordMemory keeps them (the pipeline's smoother needs them).
class RecordSink
{
 public:
  virtual ~RecordSink() = default;
  /// The robot pose after a step, then that step's associations and innovations.
  virtual void record(const results::PoseEstimate& pose, const StepReport& report) = 0;
  /// The merges of the pass after the last step (SlamRun::finish); ignored by default.
  virtual void recordFinalMerges(const std::vector<results::LandmarkMerge>& /*merges*/) {}
};

/// Keeps every record in memory.
class RecordMemory : public RecordSink
{
 public:
  void record(const results::PoseEstimate& pose, const StepReport& report) override;
  void recordFinalMerges(const std::vector<results::LandmarkMerge>& merges) override;

  std::vector<results::PoseEstimate> trajectory;
  std::vector<results::Association> associations;
  std::vector<results::Innovation> innovations;
  std::vector<results::ReadingUpdate> readings;
  std::vector<results::LandmarkMerge> merges;
  std::vector<Pose2> output;  ///< The navigation output pose per step (StepReport::output).
};

/// Feeds StepFeatures to an EkfSlamFilter in order and hands the trajectory (pose and
/// covariance per step), the associations and the innovations to a RecordSink as they come.
/// The map frame is the first step's odometry pose; every later step predicts with the
/// odometry increment from the step before. Each step also moves the navigation output pose
/// (OutputPose, in the StepReport): the pose a robot steers by, which takes the filter's
/// corrections in at bounded rates. This header keeps MRPT out of its users' includes.
class SlamRun
{
 public:
  /// Records go to `sink`, which must outlive the run; the run itself keeps none of them.
  SlamRun(const SlamOptions& options, const OdometryNoiseModel& odometryNoise, RecordSink& sink,
          const OutputPoseSettings& outputPose = {});
  /// Records are kept in memory: trajectory(), associations(), innovations().
  SlamRun(const SlamOptions& options, const OdometryNoiseModel& odometryNoise,
          const OutputPoseSettings& outputPose = {});
  ~SlamRun();
  SlamRun(const SlamRun&) = delete;
  SlamRun& operator=(const SlamRun&) = delete;

  /// Starts the filter, at the first step, on a saved map (EkfSlamFilter::addMap) instead of
  /// an empty one. Only before the first step; throws std::logic_error after it and
  /// std::invalid_argument for an unusable landmark (before changing anything).
  void startFromMap(std::vector<results::Landmark> map, bool frozen);

  /// Processes one step; throws what EkfSlamFilter::processStep throws.
  const StepReport& process(const detect::StepFeatures& features);
  /// After the last step: the final merge pass (SlamOptions::finalMergeLineGapM), its merges
  /// recorded (merges.csv, at the last step). Once; process() may not follow.
  const std::vector<results::LandmarkMerge>& finish();

  /// The records kept by a run constructed without a sink; std::logic_error otherwise.
  const std::vector<results::PoseEstimate>& trajectory() const { return memory().trajectory; }
  const std::vector<results::Association>& associations() const { return memory().associations; }
  const std::vector<results::Innovation>& innovations() const { return memory().innovations; }
  /// The raw readings that updated a landmark (readings.csv rows).
  const std::vector<results::ReadingUpdate>& readings() const { return memory().readings; }
  const std::vector<results::LandmarkMerge>& merges() const { return memory().merges; }
  std::vector<results::Landmark> map() const;
  const SlamCounts& counts() const { return counts_; }
  const EkfSlamFilter& filter() const { return *filter_; }
  /// The navigation output pose (its last() is the last step's StepReport::output).
  const OutputPose& outputPose() const { return output_; }
  /// The odometry turn-scale error the filter estimates, and its standard deviation.
  double turnScaleError() const;
  double turnScaleErrorSigma() const;
  /// The odometry heading drift [rad/m] the filter estimates (a forward increment dx turns the
  /// robot by c dx besides its reported turn), and its standard deviation.
  double headingDrift() const;
  double headingDriftSigma() const;
  /// The sonar range scale error the filter estimates from raw readings (a reading of
  /// geometric range d reads d (1 + k)), and its standard deviation.
  double rangeScaleError() const;
  double rangeScaleErrorSigma() const;

 private:
  std::unique_ptr<EkfSlamFilter> filter_;
  std::optional<Pose2> previousOdometry_;
  double previousTime_ = 0;
  OutputPose output_;
  std::vector<results::Landmark> startMap_;
  bool startMapFrozen_ = false;
  StepReport lastReport_;
  std::optional<std::vector<results::LandmarkMerge>> finalMerges_;  ///< Once finish() ran.
  const RecordMemory& memory() const;

  std::unique_ptr<RecordMemory> ownMemory_;  ///< Without a sink of the caller's.
  RecordSink* sink_;
  SlamCounts counts_;
};

}  // namespace sonarslam::slam
