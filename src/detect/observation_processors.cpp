#include <sonarslam/core/observation_conversion.h>
#include <sonarslam/detect/observation_processors.h>

#include <mrpt/obs/CObservationBearingRange.h>
#include <mrpt/obs/CObservationRange.h>
#include <mrpt/poses/CPose2D.h>
#include <mrpt/poses/CPose3D.h>

#include <cmath>

namespace sonarslam::detect
{
SonarScan ObservationScanner::scan(const mrpt::obs::CObservationRange& observation)
{
  return scans_.scan(observation);
}

SonarScan ObservationScanner::check(const mrpt::obs::CObservationRange& observation) const
{
  return scans_.check(observation);
}

void ObservationScanner::commit(const mrpt::obs::CObservationRange& observation,
                                const SonarScan& scan)
{
  scans_.commit(observation.sensorLabel, scan);
}

SonarObservationProcessor::SonarObservationProcessor(const DetectorOptions& options)
    : detector_(options)
{
}

StepFeatures SonarObservationProcessor::process(const mrpt::obs::CObservationRange& observation,
                                                const mrpt::poses::CPose2D& odometry)
{
  Step step;
  step.index = processed_;
  step.time = mrpt::Clock::toDouble(observation.timestamp);
  step.odometry = odometry.asTPose();
  step.scan = scanner_.check(observation);
  // Taken in only when the detectors accept the step (they undo a refused one themselves).
  StepFeatures features = detector_.process(step);
  scanner_.commit(observation, step.scan);
  ++processed_;
  return features;
}

TbfObservationProcessor::TbfObservationProcessor(const TbfOptions& tbf,
                                                 const WallRejectionOptions& wallRejection)
    : detector_(tbf, wallRejection)
{
}

std::vector<PointFeature> TbfObservationProcessor::process(
    const mrpt::obs::CObservationRange& observation, const Pose2& odometry)
{
  return detector_.process(odometry, scanner_.scan(observation), processed_++);
}

std::vector<PointFeature> TbfObservationProcessor::process(
    const mrpt::obs::CObservationRange& observation, const mrpt::poses::CPose2D& odometry)
{
  return process(observation, odometry.asTPose());
}

std::shared_ptr<mrpt::obs::CObservationBearingRange>
TbfObservationProcessor::processToBearingRange(const mrpt::obs::CObservationRange& observation,
                                               const mrpt::poses::CPose2D& odometry)
{
  return toBearingRange(process(observation, odometry), observation);
}

LineObservationProcessor::LineObservationProcessor(const LineDetectorOptions& options)
    : detector_(options)
{
}

std::vector<LineFeature> LineObservationProcessor::process(
    const mrpt::obs::CObservationRange& observation)
{
  return detector_.detect(scanner_.scan(observation));
}

namespace
{
std::shared_ptr<mrpt::obs::CObservationBearingRange> bearingRange(
    const std::vector<PointFeature>& points, const std::string& sensorLabel,
    mrpt::system::TTimeStamp timestamp, double maxRange)
{
  auto out = std::make_shared<mrpt::obs::CObservationBearingRange>();
  out->sensorLabel = sensorLabel;
  out->timestamp = timestamp;
  out->sensorLocationOnRobot = mrpt::poses::CPose3D();
  out->minSensorDistance = 0;
  out->maxSensorDistance = static_cast<float>(maxRange);
  out->fieldOfView_yaw = static_cast<float>(2.0 * M_PI);
  out->fieldOfView_pitch = 0;
  out->validCovariances = true;
  for (const PointFeature& p : points)
  {
    const double range = std::hypot(p.position.x, p.position.y);
    if (range <= 0) continue;  // a reflector at the robot centre has no bearing
    mrpt::obs::CObservationBearingRange::TMeasurement m;
    m.range = static_cast<float>(range);
    m.yaw = static_cast<float>(std::atan2(p.position.y, p.position.x));
    m.pitch = 0;
    m.landmarkID = -1;
    // d(range, yaw)/d(x, y) propagates the position covariance.
    Eigen::Matrix2d jacobian;
    jacobian << p.position.x / range, p.position.y / range, -p.position.y / (range * range),
        p.position.x / (range * range);
    const Eigen::Matrix2d rangeYaw = jacobian * p.covariance * jacobian.transpose();
    m.covariance.setZero();
    for (int r = 0; r < 2; ++r)
      for (int c = 0; c < 2; ++c) m.covariance(r, c) = rangeYaw(r, c);
    m.covariance(2, 2) = 1e-6;  // pitch is not measured; a tiny variance keeps it regular
    out->sensedData.push_back(m);
  }
  return out;
}
}  // namespace

std::shared_ptr<mrpt::obs::CObservationBearingRange> toBearingRange(
    const std::vector<PointFeature>& points, const std::string& sensorLabel, double time,
    double maxRange)
{
  return bearingRange(points, sensorLabel, mrpt::Clock::fromDouble(time), maxRange);
}

std::shared_ptr<mrpt::obs::CObservationBearingRange> toBearingRange(
    const std::vector<PointFeature>& points, const mrpt::obs::CObservationRange& source)
{
  return bearingRange(points, source.sensorLabel, source.timestamp, source.maxSensorDistance);
}

}  // namespace sonarslam::detect
