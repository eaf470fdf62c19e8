#pragma once
/// A whole EKF-SLAM run over a stream of detected features, with everything it produced.

#include <sonarslam/detect/features.h>
#include <sonarslam/slam/odometry_noise.h>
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
  std::size_t pointsOffered = 0, linesOffered = 0;
  std::size_t pointsPaired = 0, linesPaired = 0;
};

/// Feeds StepFeatures to an EkfSlamFilter in order and records the trajectory (pose and
/// covariance per step), the associations and the innovations. The map frame is the first
/// step's odometry pose; every later step predicts with the odometry increment from the step
/// before. This header keeps MRPT out of its users' includes.
class SlamRun
{
 public:
  SlamRun(const SlamOptions& options, const OdometryNoiseModel& odometryNoise);
  ~SlamRun();
  SlamRun(const SlamRun&) = delete;
  SlamRun& operator=(const SlamRun&) = delete;

  /// Starts the filter, at the first step, on a saved map (EkfSlamFilter::addMap) instead of
  /// an empty one. Only before the first step; throws std::logic_error after it and
  /// std::invalid_argument for an unusable landmark (before changing anything).
  void startFromMap(std::vector<LandmarkRecord> map, bool frozen);

  /// Processes one step; throws what EkfSlamFilter::processStep throws.
  const StepReport& process(const detect::StepFeatures& features);

  const std::vector<PoseRecord>& trajectory() const { return trajectory_; }
  const std::vector<AssociationRecord>& associations() const { return associations_; }
  const std::vector<InnovationRecord>& innovations() const { return innovations_; }
  std::vector<LandmarkRecord> map() const;
  const SlamCounts& counts() const { return counts_; }
  const EkfSlamFilter& filter() const { return *filter_; }
  /// The odometry turn-scale error the filter estimates, and its standard deviation.
  double turnScaleError() const;
  double turnScaleErrorSigma() const;

 private:
  std::unique_ptr<EkfSlamFilter> filter_;
  std::optional<Pose2> previousOdometry_;
  std::vector<LandmarkRecord> startMap_;
  bool startMapFrozen_ = false;
  StepReport lastReport_;
  std::vector<PoseRecord> trajectory_;
  std::vector<AssociationRecord> associations_;
  std::vector<InnovationRecord> innovations_;
  SlamCounts counts_;
};

}  // namespace sonarslam::slam
