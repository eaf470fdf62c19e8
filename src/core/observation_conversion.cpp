#include <mrpt/obs/CObservationRange.h>
#include <sonarslam/core/angle.h>
#include <sonarslam/core/observation_conversion.h>

#include <algorithm>
#include <cmath>
#include <sstream>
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

namespace
{
/// The range of one measurement on `ring` (none: no echo); throws for an unusable value.
std::optional<double> rangeOf(const mrpt::obs::CObservationRange::TMeasurement& m,
                              const SonarRing& ring)
{
  const double range = m.sensedDistance;
  if (!std::isfinite(range) || range < 0.0)
    throw std::invalid_argument("sonar id " + std::to_string(m.sensorID) + " has range " +
                                std::to_string(range) + " (must be a finite value >= 0)");
  if (range > 0.0 && range < ring.maxRange()) return range;
  return std::nullopt;
}
}  // namespace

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
    scan.ranges[*index] = rangeOf(m, *ring);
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
    if (!scan.isListed(i)) continue;
    mrpt::obs::CObservationRange::TMeasurement m;
    const auto& sensor = ring.sensor(i);
    m.sensorID = static_cast<uint16_t>(sensor.id);
    m.sensorPose = mrpt::math::TPose3D(sensor.onRobot.x, sensor.onRobot.y, 0.0,
                                       sensor.onRobot.phi, 0.0, 0.0);
    m.sensedDistance = static_cast<float>(scan.ranges[i] ? *scan.ranges[i] : noEchoValue);
    obs.sensedData.push_back(m);
  }
}

namespace
{
std::string idList(const SonarRing& ring)
{
  std::vector<int> ids;
  for (const SonarSensor& sensor : ring.sensors()) ids.push_back(sensor.id);
  std::sort(ids.begin(), ids.end());
  std::string text;
  for (const int id : ids) text += (text.empty() ? "" : " ") + std::to_string(id);
  return text;
}

std::string poseText(double x, double y, double yaw)
{
  std::ostringstream text;
  text << "(" << x << ", " << y << ", " << radToDeg(yaw) << " deg)";
  return text.str();
}
}  // namespace

ObservationScans::ObservationScans(double maxAdjacentGapRad) : maxAdjacentGap_(maxAdjacentGapRad)
{
}

SonarScan ObservationScans::scan(const mrpt::obs::CObservationRange& obs)
{
  SonarScan scan = check(obs);
  commit(obs.sensorLabel, scan);
  return scan;
}

void ObservationScans::commit(const std::string& sensorLabel, const SonarScan& scan)
{
  // Whatever the observation listed, the scan holds the ring's latest values: whole-ring
  // scans all of them, partial ones the previous values where a sensor was not listed.
  known_[sensorLabel] = {scan.ring, scan.ranges};
}

SonarScan ObservationScans::check(const mrpt::obs::CObservationRange& obs) const
{
  const std::string label = "range observation '" + obs.sensorLabel + "'";
  const auto known = known_.find(obs.sensorLabel);
  if (known == known_.end())
    return scanFromObservation(obs, ringFromObservation(obs, maxAdjacentGap_));
  const KnownRing& ring = known->second;
  // Which of the ring's sensors it lists; an id the ring does not have is refused.
  std::vector<bool> listed(ring.ring->size(), false);
  std::size_t count = 0;
  for (const auto& m : obs.sensedData)
  {
    const auto index = ring.ring->indexOfId(m.sensorID);
    if (!index)
      throw std::invalid_argument(
          label + " lists sonar id " + std::to_string(m.sensorID) + ", which its ring (ids " +
          idList(*ring.ring) + ", from the label's first observation) does not have: the first " +
          "observation of a sensor label must list its whole ring, and later ones the whole " +
          "ring or part of it");
    if (listed[*index])
      throw std::invalid_argument(label + " lists sonar id " + std::to_string(m.sensorID) +
                                  " twice");
    listed[*index] = true;
    ++count;
  }
  if (count == ring.ring->size())  // the whole ring, perhaps of new geometry
  {
    auto geometry = ringFromObservation(obs, maxAdjacentGap_);
    return scanFromObservation(obs, geometry->sameGeometryAs(*ring.ring) ? ring.ring : geometry);
  }
  // Part of the ring: the listed sensors as the ring has them, with the ring's beam.
  constexpr double kTolerance = 1e-6;  // the ring's values came from floats too
  const auto differs = [&](double a, double b) { return !(std::abs(a - b) <= kTolerance); };
  if (differs(obs.sensorConeApperture, ring.ring->aperture()) ||
      differs(obs.minSensorDistance, ring.ring->minRange()) ||
      differs(obs.maxSensorDistance, ring.ring->maxRange()))
  {
    std::ostringstream msg;
    msg << label << " lists part of its ring with another beam (aperture "
        << radToDeg(obs.sensorConeApperture) << " deg, ranges " << obs.minSensorDistance
        << " to " << obs.maxSensorDistance << " m) than the ring's ("
        << radToDeg(ring.ring->aperture()) << " deg, " << ring.ring->minRange() << " to "
        << ring.ring->maxRange() << " m)";
    throw std::invalid_argument(msg.str());
  }
  SonarScan scan;
  scan.ring = ring.ring;
  scan.ranges = ring.values;
  scan.listed = listed;
  for (const auto& m : obs.sensedData)
  {
    const std::size_t index = *ring.ring->indexOfId(m.sensorID);
    const Pose2& pose = ring.ring->sensor(index).onRobot;
    const auto& p = m.sensorPose;
    if (differs(p.x, pose.x) || differs(p.y, pose.y) ||
        differs(angleDifference(wrapToPi(p.yaw), pose.phi), 0.0))
      throw std::invalid_argument(label + " lists sonar id " + std::to_string(m.sensorID) +
                                  " at the pose " + poseText(p.x, p.y, p.yaw) +
                                  ", its ring has it at " + poseText(pose.x, pose.y, pose.phi));
    scan.ranges[index] = rangeOf(m, *ring.ring);
  }
  return scan;
}

}  // namespace sonarslam
