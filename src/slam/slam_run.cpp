#include <sonarslam/slam/ekf_slam_filter.h>
#include <sonarslam/slam/slam_run.h>

namespace sonarslam::slam
{
SlamRun::SlamRun(const SlamOptions& options, const OdometryNoiseModel& odometryNoise)
    : filter_(std::make_unique<EkfSlamFilter>(options, odometryNoise))
{
}

SlamRun::~SlamRun() = default;

void SlamRun::startFromMap(std::vector<LandmarkRecord> map, bool frozen)
{
  if (previousOdometry_) throw std::logic_error("SlamRun::startFromMap after the first step");
  // Checked now, on a scratch filter, so that a bad map is refused before it replaces one.
  EkfSlamFilter check(SlamOptions{}, OdometryNoiseModel{});
  check.addMap(map, frozen);
  startMap_ = std::move(map);
  startMapFrozen_ = frozen;
}

const StepReport& SlamRun::process(const detect::StepFeatures& features)
{
  Eigen::Vector3d increment = Eigen::Vector3d::Zero();
  if (!previousOdometry_)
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

  trajectory_.push_back({features.step, features.time, filter_->robotPose(), filter_->robotCovariance()});
  associations_.insert(associations_.end(), lastReport_.associations.begin(), lastReport_.associations.end());
  innovations_.insert(innovations_.end(), lastReport_.innovations.begin(), lastReport_.innovations.end());
  ++counts_.steps;
  counts_.pointUpdates += lastReport_.pointUpdates;
  counts_.lineUpdates += lastReport_.lineUpdates;
  counts_.pointsInitialised += lastReport_.pointsInitialised;
  counts_.linesInitialised += lastReport_.linesInitialised;
  counts_.pointsOffered += lastReport_.pointsOffered;
  counts_.linesOffered += lastReport_.linesOffered;
  counts_.pointsPaired += lastReport_.pointsPaired;
  counts_.linesPaired += lastReport_.linesPaired;
  return lastReport_;
}

std::vector<LandmarkRecord> SlamRun::map() const { return filter_->landmarks(); }

double SlamRun::turnScaleError() const { return filter_->turnScaleError(); }

double SlamRun::turnScaleErrorSigma() const { return filter_->turnScaleErrorSigma(); }

}  // namespace sonarslam::slam
