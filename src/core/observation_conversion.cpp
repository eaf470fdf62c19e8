#include <mrpt/obs/CObservationRange.h>
#include <sonarslam/core/angle.h>
#include <sonarslam/core/observation_conversion.h>

#include <cmath>
#include <stdexcept>

namespace sonarslam
{
namespace
{
bool allSensorsAtOnePose(const mrpt::obs::CObservationRange& obs)
{
  if (obs.sensedData.size() < 2) return false;
  const auto& first = obs.sensedData.front().sensorPose;
  for (const auto& m : obs.sensedData)
  {
    const auto& p = m.sensorPose;
    if (std::abs(p.x - first.x) > 1e-9 || std::abs(p.y - first.y) > 1e-9 ||
        std::abs(angleDifference(p.yaw, first.yaw)) > 1e-9)
      return false;
  }
  return true;
}
}  // namespace

std::shared_ptr<const SonarRing> ringFromObservation(const mrpt::obs::CObservationRange& obs,
                                                     double maxAdjacentGapRad)
{
  if (obs.sensedData.empty())
    throw std::invalid_argument("range observation '" + obs.sensorLabel + "' has no readings");
  if (allSensorsAtOnePose(obs))
    throw std::invalid_argument("range observation '" + obs.sensorLabel +
                                "' has no sensor poses: all " +
                                std::to_string(obs.sensedData.size()) +
                                " sensors sit at the same pose");
  std::vector<SonarSensor> sensors;
  for (const auto& m : obs.sensedData)
    sensors.push_back({static_cast<int>(m.sensorID), Pose2(m.sensorPose.x, m.sensorPose.y,
                                                           wrapToPi(m.sensorPose.yaw))});
  return std::make_shared<const SonarRing>(std::move(sensors), obs.sensorConeApperture,
                                           obs.minSensorDistance, obs.maxSensorDistance,
                                           maxAdjacentGapRad);
}

SonarScan scanFromObservation(const mrpt::obs::CObservationRange& obs,
                              std::shared_ptr<const SonarRing> ring)
{
  SonarScan scan;
  scan.ranges.assign(ring->size(), std::nullopt);
  for (const auto& m : obs.sensedData)
  {
    const auto index = ring->indexOfId(m.sensorID);
    if (!index)
      throw std::invalid_argument("sonar id " + std::to_string(m.sensorID) +
                                  " is not part of the ring");
    const double range = m.sensedDistance;
    if (!std::isfinite(range) || range < 0.0)
      throw std::invalid_argument("sonar id " + std::to_string(m.sensorID) + " has range " +
                                  std::to_string(range) + " (must be a finite value >= 0)");
    if (range > 0.0 && range < ring->maxRange()) scan.ranges[*index] = range;
  }
  scan.ring = std::move(ring);
  return scan;
}

void scanToObservation(const SonarScan& scan, mrpt::obs::CObservationRange& obs,
                       double noEchoValue)
{
  const SonarRing& ring = *scan.ring;
  obs.sensorConeApperture = static_cast<float>(ring.aperture());
  obs.minSensorDistance = static_cast<float>(ring.minRange());
  obs.maxSensorDistance = static_cast<float>(ring.maxRange());
  obs.sensedData.clear();
  for (std::size_t i = 0; i < ring.size(); ++i)
  {
    mrpt::obs::CObservationRange::TMeasurement m;
    const auto& sensor = ring.sensor(i);
    m.sensorID = static_cast<uint16_t>(sensor.id);
    m.sensorPose = mrpt::math::TPose3D(sensor.onRobot.x, sensor.onRobot.y, 0.0,
                                       sensor.onRobot.phi, 0.0, 0.0);
    m.sensedDistance = static_cast<float>(scan.ranges[i] ? *scan.ranges[i] : noEchoValue);
    obs.sensedData.push_back(m);
  }
}

}  // namespace sonarslam
