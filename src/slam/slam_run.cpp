#include "slam/ekf_slam_filter.h"
#include <sonarslam/slam/slam_run.h>

#include <stdexcept>

namespace sonarslam::slam
{
void RecordMemory::record(const results::PoseEstimate& pose, const StepReport& report)
{
  trajectory.push_back(pose);
  associations.insert(associations.end(), report.associations.begin(), report.associations.end());
  innovations.insert(innovations.end(), report.innovations.begin(), report.innovations.end());
  readings.insert(readings.end(), report.readings.begin(), report.readings.end());
  merges.insert(merges.end(), report.merges.begin(), report.merges.end());
  output.push_back(report.output.pose);
}

void RecordMemory::recordFinalMerges(const std::vector<results::LandmarkMerge>& more)
{
  merges.insert(merges.end(), more.begin(), more.end());
}

SlamRun::SlamRun(const SlamOptions& options, const OdometryNoiseModel& odometryNoise,
                 RecordSink& sink, const OutputPoseSettings& outputPose)
    : filter_(std::make_unique<EkfSlamFilter>(options, odometryNoise)),
      output_(outputPose),
      sink_(&sink)
{
}

SlamRun::SlamRun(const SlamOptions& options, const OdometryNoiseModel& odometryNoise,
                 const OutputPoseSettings& outputPose)
    : filter_(std::make_unique<EkfSlamFilter>(options, odometryNoise)),
      output_(outputPose),
      ownMemory_(std::make_unique<RecordMemory>()),
      sink_(ownMemory_.get())
{
}

const RecordMemory& SlamRun::memory() const
{
  if (!ownMemory_) throw std::logic_error("SlamRun: the records went to the caller's sink");
  return *ownMemory_;
}

SlamRun::~SlamRun() = default;

void SlamRun::startFromMap(std::vector<results::Landmark> map, bool frozen)
{
  if (previousOdometry_) throw std::logic_error("SlamRun::startFromMap after the first step");
  // Checked now, on a scratch filter, so that a bad map is refused before it replaces one.
  EkfSlamFilter check(SlamOptions{}, OdometryNoiseModel{});
  check.addMap(map, frozen);
  startMap_ = std::move(map);
  startMapFrozen_ = frozen;
}

const std::vector<results::LandmarkMerge>& SlamRun::finish()
{
  if (finalMerges_) throw std::logic_error("SlamRun::finish called twice");
  finalMerges_ = previousOdometry_ ? filter_->finalMerges() : std::vector<results::LandmarkMerge>{};
  sink_->recordFinalMerges(*finalMerges_);
  return *finalMerges_;
}

const StepReport& SlamRun::process(const detect::StepFeatures& features)
{
  if (finalMerges_) throw std::logic_error("SlamRun::process after finish");
  Eigen::Vector3d increment = Eigen::Vector3d::Zero();
  const bool first = !previousOdometry_;
  // The odometry calibration the prediction of this step uses (before its update).
  const double turnScaleError = first ? 0.0 : filter_->turnScaleError();
  const double headingDrift = first ? 0.0 : filter_->headingDrift();
  if (first)
  {
    filter_->start(features.odometry);
    if (!startMap_.empty() || startMapFrozen_) filter_->addMap(startMap_, startMapFrozen_);
  }
  else
  {
    const Pose2 d = between(*previousOdometry_, features.odometry);
    increment << d.x, d.y, d.phi;
  }
  previousOdometry_ = features.odometry;
  lastReport_ = filter_->processStep(features, increment);
  const Pose2 estimate = filter_->robotPose();
  lastReport_.output =
      first ? output_.start(estimate)
            : output_.step(Pose2(increment[0], increment[1], increment[2]),
                           features.time - previousTime_, estimate, turnScaleError, headingDrift);
  previousTime_ = features.time;

  sink_->record({features.step, features.time, estimate, filter_->robotCovariance()},
                lastReport_);
  ++counts_.steps;
  counts_.pointUpdates += lastReport_.pointUpdates;
  counts_.lineUpdates += lastReport_.lineUpdates;
  counts_.pointsInitialised += lastReport_.pointsInitialised;
  counts_.linesInitialised += lastReport_.linesInitialised;
  counts_.newWallPiecesJoined += lastReport_.newWallPiecesJoined;
  counts_.pointsOffered += lastReport_.pointsOffered;
  counts_.linesOffered += lastReport_.linesOffered;
  counts_.pointsPaired += lastReport_.pointsPaired;
  counts_.linesPaired += lastReport_.linesPaired;
  return lastReport_;
}

std::vector<results::Landmark> SlamRun::map() const { return filter_->landmarks(); }

double SlamRun::turnScaleError() const { return filter_->turnScaleError(); }

double SlamRun::turnScaleErrorSigma() const { return filter_->turnScaleErrorSigma(); }

double SlamRun::headingDrift() const { return filter_->headingDrift(); }

double SlamRun::headingDriftSigma() const { return filter_->headingDriftSigma(); }

double SlamRun::rangeScaleError() const { return filter_->rangeScaleError(); }

double SlamRun::rangeScaleErrorSigma() const { return filter_->rangeScaleErrorSigma(); }

}  // namespace sonarslam::slam
