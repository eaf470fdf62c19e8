#pragma once
// Hand-built rings and noise-free scans for the detector tests: exact echoes from one point
// reflector or one specular wall, so that every expected value follows from geometry.

#include <sonarslam/core/angle.h>
#include <sonarslam/core/sonar_arc.h>
#include <sonarslam/core/sonar_ring.h>
#include <sonarslam/core/sonar_scan.h>

#include <cmath>
#include <memory>
#include <optional>

namespace sonarslam::detect::synthetic
{
/// `count` sonars evenly spaced by heading on a circle of `radius` metres, each facing
/// outwards; 22.5 degree aperture (the paper's ring when count = 16).
inline std::shared_ptr<const SonarRing> uniformRing(int count = 16, double radius = 0.2,
                                                    double maxRange = 6.0)
{
  std::vector<SonarSensor> sensors;
  for (int i = 0; i < count; ++i)
  {
    const double heading = wrapToPi(2.0 * kPi * i / count);
    sensors.push_back({i, Pose2(radius * std::cos(heading), radius * std::sin(heading), heading)});
  }
  return std::make_shared<const SonarRing>(sensors, degToRad(22.5), 0.1, maxRange);
}

/// ARIA's P3-DX front ring (DESIGN.md): 8 sonars at 90, 50, 30, 10, -10, -30, -50, -90 deg,
/// ids 0..7; 22.5 degree aperture, 0.1-5 m.
inline std::shared_ptr<const SonarRing> pioneerFrontRing()
{
  const double xy[8][3] = {{0.069, 0.136, 90},  {0.114, 0.119, 50},  {0.148, 0.078, 30},
                           {0.166, 0.027, 10},  {0.166, -0.027, -10}, {0.148, -0.078, -30},
                           {0.114, -0.119, -50}, {0.069, -0.136, -90}};
  std::vector<SonarSensor> sensors;
  for (int i = 0; i < 8; ++i) sensors.push_back({i, Pose2(xy[i][0], xy[i][1], degToRad(xy[i][2]))});
  return std::make_shared<const SonarRing>(sensors, degToRad(22.5), 0.1, 5.0);
}

/// Each sonar hears the point `reflector` (world frame) when it lies within +-halfAperture of
/// its axis, at the exact distance; otherwise no echo.
inline SonarScan pointEchoScan(const std::shared_ptr<const SonarRing>& ring, const Pose2& robot,
                               const Point2& reflector, double halfAperture = degToRad(11.25))
{
  SonarScan scan{ring, std::vector<std::optional<double>>(ring->size())};
  for (std::size_t i = 0; i < ring->size(); ++i)
  {
    const Pose2 s = compose(robot, ring->sensor(i).onRobot);
    const double bearing = std::atan2(reflector.y - s.y, reflector.x - s.x);
    if (std::abs(angleDifference(bearing, s.phi)) <= halfAperture)
      scan.ranges[i] = std::hypot(reflector.x - s.x, reflector.y - s.y);
  }
  return scan;
}

/// Specular echoes from the infinite wall {p : p.x cos(alpha) + p.y sin(alpha) = rho} (world
/// frame): a sonar whose axis is within `lobe` of the wall normal reads its perpendicular
/// distance to the wall.
inline SonarScan wallEchoScan(const std::shared_ptr<const SonarRing>& ring, const Pose2& robot,
                              double rho, double alpha, double lobe = degToRad(25.0))
{
  SonarScan scan{ring, std::vector<std::optional<double>>(ring->size())};
  for (std::size_t i = 0; i < ring->size(); ++i)
  {
    const Pose2 s = compose(robot, ring->sensor(i).onRobot);
    const double distance = rho - (s.x * std::cos(alpha) + s.y * std::sin(alpha));
    if (distance > 0 && std::abs(angleDifference(s.phi, alpha)) <= lobe) scan.ranges[i] = distance;
  }
  return scan;
}

}  // namespace sonarslam::detect::synthetic
