#pragma once
/// The measurement model of each landmark type, written once and shared by the EKF (slam
/// stage: its Jacobians are these functions differentiated with ceres::Jet, see
/// slam/observation_models.h) and the Ceres smoother (smooth stage: its factors' residuals).
///
/// Every function is a template over the scalar T: double, or ceres::Jet for automatic
/// differentiation. The header includes neither Ceres nor MRPT; a non-double T only needs the
/// arithmetic, sin, cos and comparisons ceres::Jet has, and its value as the member `a` (see
/// valueOf).
///
/// Conventions. Robot pose (x, y, theta) in the world frame. A point landmark is world (x, y)
/// and is measured as its (x, y) coordinates in the robot frame. A line landmark is world
/// (rho, alpha): the points p with p . (cos alpha, sin alpha) = rho; it is measured in the robot
/// frame as (rho, alpha) with rho >= 0 and alpha in (-pi, pi] (the detectors' convention: the
/// normal points from the sensor to the wall). A world line may be stored with either sign of
/// rho; (rho, alpha) and (-rho, alpha + pi) are the same line and predict the same measurement.
/// A single sonar reading of a point landmark is a range (observeRange): the distance from the
/// transducer, wherever it was when it fired, to the landmark's surface; of a wall, the
/// transducer's perpendicular distance to it (observeWallRange). A point landmark may
/// be a cylinder (a pole, a column) of centre (x, y) and radius r >= 0: a point feature then
/// measures the surface point facing the robot (observeCylinderPoint).

#include <sonarslam/core/angle.h>

#include <Eigen/Core>

namespace sonarslam::models
{
template <typename T>
using Vector2T = Eigen::Matrix<T, 2, 1>;
template <typename T>
using Vector3T = Eigen::Matrix<T, 3, 1>;

/// The value of a scalar: itself for double, the member `a` of a ceres::Jet.
inline double valueOf(double v) { return v; }
template <typename T>
double valueOf(const T& jet)
{
  return jet.a;
}

/// An angle wrapped into (-pi, pi]; for a Jet only the value moves (by a multiple of 2 pi),
/// its derivatives are those of the unwrapped angle. For double it is exactly wrapToPi.
inline double wrapAngle(double angle) { return wrapToPi(angle); }
template <typename T>
T wrapAngle(const T& angle)
{
  const double v = valueOf(angle);
  return angle + (wrapToPi(v) - v);
}

/// The world point `point` in the frame of `robot`: R(theta)^T (p - t).
template <typename T>
Vector2T<T> observePoint(const Vector3T<T>& robot, const Vector2T<T>& point)
{
  using std::cos;
  using std::sin;
  const T c = cos(robot[2]), s = sin(robot[2]);
  const T dx = point[0] - robot[0], dy = point[1] - robot[1];
  return Vector2T<T>(c * dx + s * dy, -s * dx + c * dy);
}

/// The world point at robot-frame position `measurement`: t + R(theta) z (observePoint's
/// inverse).
template <typename T>
Vector2T<T> pointFromMeasurement(const Vector3T<T>& robot, const Vector2T<T>& measurement)
{
  using std::cos;
  using std::sin;
  const T c = cos(robot[2]), s = sin(robot[2]);
  return Vector2T<T>(robot[0] + (c * measurement[0] - s * measurement[1]),
                     robot[1] + (s * measurement[0] + c * measurement[1]));
}

/// The line (rho, alpha), alpha in (-pi, pi], written with rho >= 0: when rho < 0,
/// (-rho, alpha + pi) wrapped, the same line; otherwise unchanged.
template <typename T>
Vector2T<T> withNonNegativeRho(const Vector2T<T>& line)
{
  if (line[0] < T(0.0)) return Vector2T<T>(-line[0], wrapAngle(line[1] + T(kPi)));
  return line;
}

/// The world line `line` in the frame of `robot`, with the sign of rho it has there:
/// (rho - x cos(alpha) - y sin(alpha), alpha - theta), the angle wrapped. Negative rho means
/// the robot is on the side the world normal points to.
template <typename T>
Vector2T<T> lineInRobotFrame(const Vector3T<T>& robot, const Vector2T<T>& line)
{
  using std::cos;
  using std::sin;
  const T c = cos(line[1]), s = sin(line[1]);
  return Vector2T<T>(line[0] - robot[0] * c - robot[1] * s, wrapAngle(line[1] - robot[2]));
}

/// What the sonar measures of the world line `line` from `robot`: lineInRobotFrame in the
/// detectors' convention (rho >= 0). Which of the two writings is used depends only on the
/// side of the line the robot is on, never on the measurement.
template <typename T>
Vector2T<T> observeLine(const Vector3T<T>& robot, const Vector2T<T>& line)
{
  return withNonNegativeRho(lineInRobotFrame(robot, line));
}

/// The world line of the robot-frame line `measurement` (observeLine's inverse), with
/// rho >= 0 and alpha in (-pi, pi].
template <typename T>
Vector2T<T> lineFromMeasurement(const Vector3T<T>& robot, const Vector2T<T>& measurement)
{
  using std::cos;
  using std::sin;
  const T alpha = measurement[1] + robot[2];
  const T c = cos(alpha), s = sin(alpha);
  return withNonNegativeRho(
      Vector2T<T>(measurement[0] + robot[0] * c + robot[1] * s, wrapAngle(alpha)));
}

/// The world position of a transducer mounted at `mount` (x, y in the robot frame) on
/// `robot`: t + R(theta) mount. The mount is a constant (no derivative slot).
template <typename T>
Vector2T<T> transducerPosition(const Vector3T<T>& robot, const Eigen::Vector2d& mount)
{
  using std::cos;
  using std::sin;
  const T c = cos(robot[2]), s = sin(robot[2]);
  return Vector2T<T>(robot[0] + (c * mount.x() - s * mount.y()),
                     robot[1] + (s * mount.x() + c * mount.y()));
}

/// The point of the cylinder of centre `centre` and radius `radius` that faces the world
/// point `viewpoint` t: c + r (t - c) / |t - c|, the point TBF finds of a pole or column (the
/// echo comes from the nearest surface). Radius 0 gives the centre itself. Undefined
/// (infinite derivative) with the viewpoint at the centre.
template <typename T>
Vector2T<T> cylinderSurfacePoint(const Vector2T<T>& viewpoint, const Vector2T<T>& centre, const T& radius)
{
  using std::sqrt;
  const T dx = viewpoint[0] - centre[0], dy = viewpoint[1] - centre[1];
  const T distance = sqrt(dx * dx + dy * dy);
  return Vector2T<T>(centre[0] + radius * dx / distance, centre[1] + radius * dy / distance);
}

/// A point feature of the cylinder (centre, radius) seen from `robot`: the surface point
/// facing the viewpoint at `viewOffset` in the robot frame (cylinderSurfacePoint), in the
/// robot frame. TBF intersects the current reading's arc with arcs of the last half metre of
/// travel, so the surface point it finds faces a point behind the robot: viewOffset (-lag, 0);
/// (0, 0) is the robot itself. The offset is a constant (no derivative slot). With radius 0 it
/// is observePoint(robot, centre).
template <typename T>
Vector2T<T> observeCylinderPoint(const Vector3T<T>& robot, const Vector2T<T>& centre, const T& radius,
                                 const Eigen::Vector2d& viewOffset)
{
  return observePoint(robot, cylinderSurfacePoint(transducerPosition(robot, viewOffset), centre, radius));
}

/// The range a sonar reading measures of a point landmark (a cylinder of centre `point` and
/// radius `radius`; radius 0 for a corner, an edge or a thin pole) from the transducer
/// mounted at `mount` on `robot`: z = |p - s| - r, the distance from the transducer to the
/// nearest point of the cylinder's surface. Undefined (infinite derivative) with the
/// transducer at the centre; the EKF never asks there (its cone gate needs a range past the
/// sensor's minimum).
template <typename T>
T observeRange(const Vector3T<T>& robot, const Vector2T<T>& point, const Eigen::Vector2d& mount,
               const T& radius)
{
  using std::sqrt;
  const Vector2T<T> s = transducerPosition(robot, mount);
  const T dx = point[0] - s[0], dy = point[1] - s[1];
  return sqrt(dx * dx + dy * dy) - radius;
}

/// The range a sonar reading measures of a wall (the world line `line`) from the transducer
/// mounted at `mount` on `robot`, when the wall's normal through the transducer lies within
/// the wall lobe of the beam's axis (a specular echo: the first echo comes from the foot of
/// the perpendicular): z = |rho - s . (cos alpha, sin alpha)|, the transducer's distance to
/// the line. Either writing of the line gives the same range. Not differentiable with the
/// transducer on the line; the EKF never asks there (its gates need a range past the
/// sensor's minimum).
template <typename T>
T observeWallRange(const Vector3T<T>& robot, const Vector2T<T>& line, const Eigen::Vector2d& mount)
{
  using std::cos;
  using std::sin;
  const Vector2T<T> s = transducerPosition(robot, mount);
  const T d = line[0] - s[0] * cos(line[1]) - s[1] * sin(line[1]);
  return d < T(0.0) ? T(-d) : d;
}

/// prediction - measurement, the second component wrapped when it is a line's angle (the
/// residual of a smoother factor, the negated innovation of the EKF).
template <typename T>
Vector2T<T> measurementError(bool isLine, const Vector2T<T>& prediction,
                             const Vector2T<T>& measurement)
{
  Vector2T<T> e = prediction - measurement;
  if (isLine) e[1] = wrapAngle(e[1]);
  return e;
}

}  // namespace sonarslam::models
