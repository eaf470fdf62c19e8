#pragma once
// Private to the smooth stage: the residual functors of the smoother's factors, for
// ceres::AutoDiffCostFunction. Each residual is (prediction - measurement), angles wrapped,
// multiplied by the upper-triangular square-root information U (U^T U = covariance^-1), so its
// squared norm is the Mahalanobis distance of the measurement.

#include "angle_manifold.h"

#include <sonarslam/core/measurement_models.h>

#include <ceres/autodiff_cost_function.h>

#include <Eigen/Core>

namespace sonarslam::smooth::detail
{
/// The pose of b seen from a, for pose blocks (x, y, theta).
template <typename T>
void relativePose(const T* a, const T* b, T* aToB)
{
  using std::cos;
  using std::sin;
  const T dx = b[0] - a[0];
  const T dy = b[1] - a[1];
  const T c = cos(a[2]);
  const T s = sin(a[2]);
  aToB[0] = c * dx + s * dy;
  aToB[1] = -s * dx + c * dy;
  aToB[2] = wrapAngle(b[2] - a[2]);
}

/// Odometry between consecutive poses: the measured increment (dx, dy, dtheta) in the frame of
/// the earlier pose. Parameter blocks: pose a (3), pose b (3).
class OdometryResidual
{
 public:
  OdometryResidual(const Eigen::Vector3d& increment, const Eigen::Matrix3d& sqrtInformation)
      : increment_(increment), sqrtInformation_(sqrtInformation)
  {
  }

  template <typename T>
  bool operator()(const T* a, const T* b, T* residual) const
  {
    T predicted[3];
    relativePose(a, b, predicted);
    const Eigen::Matrix<T, 3, 1> error(predicted[0] - T(increment_[0]),
                                       predicted[1] - T(increment_[1]),
                                       wrapAngle(predicted[2] - T(increment_[2])));
    Eigen::Map<Eigen::Matrix<T, 3, 1>> whitened(residual);
    whitened = sqrtInformation_.cast<T>() * error;
    return true;
  }

  static ceres::CostFunction* create(const Eigen::Vector3d& increment,
                                     const Eigen::Matrix3d& sqrtInformation)
  {
    return new ceres::AutoDiffCostFunction<OdometryResidual, 3, 3, 3>(
        new OdometryResidual(increment, sqrtInformation));
  }

 private:
  Eigen::Vector3d increment_;
  Eigen::Matrix3d sqrtInformation_;
};

/// OdometryResidual with the odometry's systematic errors, the EKF's vehicle states: its turns
/// are (1 + s) times too small and it turns by c dx less than the robot over a forward increment
/// dx (the turn scale error s, [slam] initial_sigma_turn_scale; the heading drift c per metre,
/// initial_sigma_heading_drift), so the robot's heading increment is dtheta (1 + s) + c dx.
/// Parameter blocks: pose a (3), pose b (3), s (1), c (1).
class BiasedOdometryResidual
{
 public:
  BiasedOdometryResidual(const Eigen::Vector3d& increment, const Eigen::Matrix3d& sqrtInformation)
      : increment_(increment), sqrtInformation_(sqrtInformation)
  {
  }

  template <typename T>
  bool operator()(const T* a, const T* b, const T* turnScale, const T* headingDrift, T* residual) const
  {
    T predicted[3];
    relativePose(a, b, predicted);
    const T turn = T(increment_[2]) * (T(1.0) + turnScale[0]) + headingDrift[0] * T(increment_[0]);
    const Eigen::Matrix<T, 3, 1> error(predicted[0] - T(increment_[0]), predicted[1] - T(increment_[1]),
                                       wrapAngle(predicted[2] - turn));
    Eigen::Map<Eigen::Matrix<T, 3, 1>> whitened(residual);
    whitened = sqrtInformation_.cast<T>() * error;
    return true;
  }

  static ceres::CostFunction* create(const Eigen::Vector3d& increment,
                                     const Eigen::Matrix3d& sqrtInformation)
  {
    return new ceres::AutoDiffCostFunction<BiasedOdometryResidual, 3, 3, 3, 1, 1>(
        new BiasedOdometryResidual(increment, sqrtInformation));
  }

 private:
  Eigen::Vector3d increment_;
  Eigen::Matrix3d sqrtInformation_;
};

/// A landmark measured in the robot frame: the residual is models::measurementError of the
/// shared measurement model (core/measurement_models.h, the EKF's model too) and the
/// measurement. `Model` is models::observePoint or models::observeLine as a functor; blocks:
/// pose (3), landmark (2).
template <typename Model, bool kIsLine>
class LandmarkObservationResidual
{
 public:
  LandmarkObservationResidual(const Eigen::Vector2d& measurement,
                              const Eigen::Matrix2d& sqrtInformation)
      : measurement_(measurement), sqrtInformation_(sqrtInformation)
  {
  }

  template <typename T>
  bool operator()(const T* pose, const T* landmark, T* residual) const
  {
    const models::Vector3T<T> robot(pose[0], pose[1], pose[2]);
    const models::Vector2T<T> parameters(landmark[0], landmark[1]);
    const models::Vector2T<T> error =
        models::measurementError<T>(kIsLine, Model()(robot, parameters), measurement_.cast<T>());
    Eigen::Map<Eigen::Matrix<T, 2, 1>> whitened(residual);
    whitened = sqrtInformation_.cast<T>() * error;
    return true;
  }

  static ceres::CostFunction* create(const Eigen::Vector2d& measurement,
                                     const Eigen::Matrix2d& sqrtInformation)
  {
    return new ceres::AutoDiffCostFunction<LandmarkObservationResidual, 2, 3, 2>(
        new LandmarkObservationResidual(measurement, sqrtInformation));
  }

 private:
  Eigen::Vector2d measurement_;
  Eigen::Matrix2d sqrtInformation_;
};

/// A point feature of a cylinder landmark (a pole, a column): the surface point facing the
/// robot (models::observeCylinderPoint, the EKF's model too) in the robot frame. Blocks: pose
/// (3), centre (2), radius (1). The surface point faces the robot-frame point `viewOffset`
/// (see models::observeCylinderPoint).
class CylinderObservationResidual
{
 public:
  CylinderObservationResidual(const Eigen::Vector2d& measurement, const Eigen::Matrix2d& sqrtInformation,
                              const Eigen::Vector2d& viewOffset)
      : measurement_(measurement), sqrtInformation_(sqrtInformation), viewOffset_(viewOffset)
  {
  }

  template <typename T>
  bool operator()(const T* pose, const T* centre, const T* radius, T* residual) const
  {
    const models::Vector3T<T> robot(pose[0], pose[1], pose[2]);
    const models::Vector2T<T> c(centre[0], centre[1]);
    const models::Vector2T<T> error = models::measurementError<T>(
        false, models::observeCylinderPoint(robot, c, radius[0], viewOffset_), measurement_.cast<T>());
    Eigen::Map<Eigen::Matrix<T, 2, 1>> whitened(residual);
    whitened = sqrtInformation_.cast<T>() * error;
    return true;
  }

  static ceres::CostFunction* create(const Eigen::Vector2d& measurement,
                                     const Eigen::Matrix2d& sqrtInformation,
                                     const Eigen::Vector2d& viewOffset)
  {
    return new ceres::AutoDiffCostFunction<CylinderObservationResidual, 2, 3, 2, 1>(
        new CylinderObservationResidual(measurement, sqrtInformation, viewOffset));
  }

 private:
  Eigen::Vector2d measurement_;
  Eigen::Matrix2d sqrtInformation_;
  Eigen::Vector2d viewOffset_;
};

/// A Gaussian prior of standard deviation sigma on a radius (or on the range scale error k, the
/// turn scale error s, the heading drift c), zero-mean unless given: residual (r - mean) / sigma.
/// Keeps the radius of a cylinder seen from one direction only (where r and the centre are
/// confounded) near 0. Block: radius (1).
class RadiusPriorResidual
{
 public:
  explicit RadiusPriorResidual(double sigma, double mean = 0.0) : sigma_(sigma), mean_(mean) {}

  template <typename T>
  bool operator()(const T* radius, T* residual) const
  {
    residual[0] = (radius[0] - T(mean_)) / T(sigma_);
    return true;
  }

  static ceres::CostFunction* create(double sigma, double mean = 0.0)
  {
    return new ceres::AutoDiffCostFunction<RadiusPriorResidual, 1, 1>(new RadiusPriorResidual(sigma, mean));
  }

 private:
  double sigma_;
  double mean_;
};

/// Two walls meeting at a right angle (the filter's [slam] right_angle_sigma_deg prior): the
/// direction of wall a minus wall b's, less `quarterTurns` quarter turns, is 0 with `sigma`
/// (rad). Residual wrap(alpha_a - alpha_b - quarterTurns pi / 2) / sigma. Blocks: line a (2),
/// line b (2).
class RightAngleResidual
{
 public:
  RightAngleResidual(int quarterTurns, double sigma) : quarterTurns_(quarterTurns), sigma_(sigma) {}

  template <typename T>
  bool operator()(const T* a, const T* b, T* residual) const
  {
    residual[0] = wrapAngle(a[1] - b[1] - T(0.5 * kPi * quarterTurns_)) / T(sigma_);
    return true;
  }

  static ceres::CostFunction* create(int quarterTurns, double sigma)
  {
    return new ceres::AutoDiffCostFunction<RightAngleResidual, 1, 2, 2>(new RightAngleResidual(quarterTurns, sigma));
  }

 private:
  int quarterTurns_;
  double sigma_;
};

/// A raw reading of a wall (models::observeWallRange, the EKF's model): the transducer's
/// perpendicular range to the line from `mount` (its position at firing time in the frame of
/// the step's pose), read as d (1 + k) with k the run's range scale error, as the EKF applies
/// it. Residual ((1 + k) d - range) / sigma. Blocks: pose (3), line (2), k (1).
class WallReadingResidual
{
 public:
  WallReadingResidual(const Eigen::Vector2d& mount, double range, double sigma)
      : mount_(mount), range_(range), sigma_(sigma)
  {
  }

  template <typename T>
  bool operator()(const T* pose, const T* line, const T* rangeScale, T* residual) const
  {
    const models::Vector3T<T> robot(pose[0], pose[1], pose[2]);
    const models::Vector2T<T> l(line[0], line[1]);
    residual[0] = (models::observeWallRange(robot, l, mount_) * (T(1.0) + rangeScale[0]) - T(range_)) / T(sigma_);
    return true;
  }

  static ceres::CostFunction* create(const Eigen::Vector2d& mount, double range, double sigma)
  {
    return new ceres::AutoDiffCostFunction<WallReadingResidual, 1, 3, 2, 1>(
        new WallReadingResidual(mount, range, sigma));
  }

 private:
  Eigen::Vector2d mount_;
  double range_, sigma_;
};

/// A raw reading of a point landmark, a cylinder of centre c and radius r
/// (models::observeRange, the EKF's model: |c - s| - r from the transducer s at `mount`), read
/// as d (1 + k). Residual ((1 + k) d - range) / sigma. Blocks: pose (3), centre (2), radius
/// (1), k (1).
class PointReadingResidual
{
 public:
  PointReadingResidual(const Eigen::Vector2d& mount, double range, double sigma)
      : mount_(mount), range_(range), sigma_(sigma)
  {
  }

  template <typename T>
  bool operator()(const T* pose, const T* centre, const T* radius, const T* rangeScale, T* residual) const
  {
    const models::Vector3T<T> robot(pose[0], pose[1], pose[2]);
    const models::Vector2T<T> c(centre[0], centre[1]);
    residual[0] =
        (models::observeRange(robot, c, mount_, radius[0]) * (T(1.0) + rangeScale[0]) - T(range_)) / T(sigma_);
    return true;
  }

  static ceres::CostFunction* create(const Eigen::Vector2d& mount, double range, double sigma)
  {
    return new ceres::AutoDiffCostFunction<PointReadingResidual, 1, 3, 2, 1, 1>(
        new PointReadingResidual(mount, range, sigma));
  }

 private:
  Eigen::Vector2d mount_;
  double range_, sigma_;
};

/// models::observePoint as a functor.
struct ObservePoint
{
  template <typename T>
  models::Vector2T<T> operator()(const models::Vector3T<T>& robot, const models::Vector2T<T>& point) const
  {
    return models::observePoint(robot, point);
  }
};

/// models::observeLine as a functor.
struct ObserveLine
{
  template <typename T>
  models::Vector2T<T> operator()(const models::Vector3T<T>& robot, const models::Vector2T<T>& line) const
  {
    return models::observeLine(robot, line);
  }
};

/// A point landmark (x, y) measured in the robot frame as (x, y).
using PointObservationResidual = LandmarkObservationResidual<ObservePoint, false>;

/// A world line (rho, alpha) measured in the robot frame as (rho, alpha) with rho >= 0. The
/// world line may be stored with either sign of rho: the model writes the prediction with
/// rho >= 0 from the side of the line the robot is on, as the EKF does, so a line seen from its
/// far side, or stored as (-rho, alpha + pi), still gives a small residual.
using LineObservationResidual = LandmarkObservationResidual<ObserveLine, true>;

}  // namespace sonarslam::smooth::detail
