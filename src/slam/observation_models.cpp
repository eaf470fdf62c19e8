#include <sonarslam/core/angle.h>
#include "slam/observation_models.h"

#include <cmath>

namespace sonarslam::slam
{
PredictedMeasurement predictPoint(const Vector3& robot, const Vector2& landmark)
{
  const double c = std::cos(robot.z()), s = std::sin(robot.z());
  const double dx = landmark.x() - robot.x(), dy = landmark.y() - robot.y();
  PredictedMeasurement p;
  p.h << c * dx + s * dy, -s * dx + c * dy;
  // d/d(x, y) is -R^T; d/dtheta rotates the measurement by -90 degrees: (h.y, -h.x).
  p.dhByRobot << -c, -s, p.h.y(),  //
      s, -c, -p.h.x();
  p.dhByLandmark << c, s,  //
      -s, c;
  return p;
}

PredictedMeasurement predictLine(const Vector3& robot, const Vector2& landmark)
{
  const double rho = landmark.x(), alpha = landmark.y();
  const double c = std::cos(alpha), s = std::sin(alpha);
  PredictedMeasurement p;
  p.h << rho - robot.x() * c - robot.y() * s, wrapToPi(alpha - robot.z());
  p.dhByRobot << -c, -s, 0.0,  //
      0.0, 0.0, -1.0;
  p.dhByLandmark << 1.0, robot.x() * s - robot.y() * c,  //
      0.0, 1.0;
  if (p.h.x() < 0.0)
  {
    // The robot sees the line from the side its normal points away from: the detectors report
    // it with the opposite normal, so flip to their convention (rho >= 0).
    p.h << -p.h.x(), wrapToPi(p.h.y() + kPi);
    p.dhByRobot.row(0) *= -1.0;
    p.dhByLandmark.row(0) *= -1.0;
  }
  return p;
}

InitialisedLandmark pointFromMeasurement(const Vector3& robot, const Vector2& measurement)
{
  const double c = std::cos(robot.z()), s = std::sin(robot.z());
  InitialisedLandmark l;
  const Vector2 rotated(c * measurement.x() - s * measurement.y(),
                        s * measurement.x() + c * measurement.y());
  l.y = robot.head<2>() + rotated;
  l.dgByRobot << 1.0, 0.0, -rotated.y(),  //
      0.0, 1.0, rotated.x();
  l.dgByMeasurement << c, -s,  //
      s, c;
  return l;
}

InitialisedLandmark lineFromMeasurement(const Vector3& robot, const Vector2& measurement)
{
  const double alpha = measurement.y() + robot.z();
  const double c = std::cos(alpha), s = std::sin(alpha);
  // d(x cos(alpha) + y sin(alpha)) / d(alpha): alpha moves with both theta and the measured alpha.
  const double dOffsetByAlpha = -robot.x() * s + robot.y() * c;
  InitialisedLandmark l;
  l.y << measurement.x() + robot.x() * c + robot.y() * s, wrapToPi(alpha);
  l.dgByRobot << c, s, dOffsetByAlpha,  //
      0.0, 0.0, 1.0;
  l.dgByMeasurement << 1.0, dOffsetByAlpha,  //
      0.0, 1.0;
  if (l.y.x() < 0.0)
  {
    l.y << -l.y.x(), wrapToPi(l.y.y() + kPi);
    l.dgByRobot.row(0) *= -1.0;
    l.dgByMeasurement.row(0) *= -1.0;
  }
  return l;
}

Vector2 innovation(bool isLine, const Vector2& z, const Vector2& h)
{
  Vector2 nu = z - h;
  if (isLine) nu.y() = wrapToPi(nu.y());
  return nu;
}

}  // namespace sonarslam::slam
