#include <sonarslam/core/angle.h>
#include <sonarslam/core/sonar_arc.h>
#include <sonarslam/core/sonar_ring.h>

#include <cmath>

namespace sonarslam
{
bool SonarArc::containsBearing(double bearing, double tolerance) const
{
  return std::abs(angleDifference(bearing, axis)) <= halfAperture + tolerance;
}

Point2 SonarArc::pointAt(double bearing) const
{
  return {centre.x + radius * std::cos(bearing), centre.y + radius * std::sin(bearing)};
}

SonarArc makeArc(const Pose2& robotPose, const SonarRing& ring, std::size_t sensorIndex,
                 double range)
{
  const Pose2 sensorInWorld = compose(robotPose, ring.sensor(sensorIndex).onRobot);
  SonarArc arc;
  arc.centre = {sensorInWorld.x, sensorInWorld.y};
  arc.radius = range;
  arc.axis = wrapToPi(sensorInWorld.phi);
  arc.halfAperture = 0.5 * ring.aperture();
  return arc;
}

}  // namespace sonarslam
