#pragma once
// Private to the smooth stage: the residual functors of the smoother's factors, for
// ceres::AutoDiffCostFunction. Each residual is (prediction - measurement), angles wrapped,
// multiplied by the upper-triangular square-root information U (U^T U = covariance^-1), so its
// squared norm is the Mahalanobis distance of the measurement.

#include "angle_manifold.h"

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

/// A point landmark (x, y) measured in the robot frame. Parameter blocks: pose (3), point (2).
class PointObservationResidual
{
 public:
  PointObservationResidual(const Eigen::Vector2d& measurement,
                           const Eigen::Matrix2d& sqrtInformation)
      : measurement_(measurement), sqrtInformation_(sqrtInformation)
  {
  }

  template <typename T>
  bool operator()(const T* pose, const T* point, T* residual) const
  {
    using std::cos;
    using std::sin;
    const T dx = point[0] - pose[0];
    const T dy = point[1] - pose[1];
    const T c = cos(pose[2]);
    const T s = sin(pose[2]);
    const Eigen::Matrix<T, 2, 1> error(c * dx + s * dy - T(measurement_[0]),
                                       -s * dx + c * dy - T(measurement_[1]));
    Eigen::Map<Eigen::Matrix<T, 2, 1>> whitened(residual);
    whitened = sqrtInformation_.cast<T>() * error;
    return true;
  }

  static ceres::CostFunction* create(const Eigen::Vector2d& measurement,
                                     const Eigen::Matrix2d& sqrtInformation)
  {
    return new ceres::AutoDiffCostFunction<PointObservationResidual, 2, 3, 2>(
        new PointObservationResidual(measurement, sqrtInformation));
  }

 private:
  Eigen::Vector2d measurement_;
  Eigen::Matrix2d sqrtInformation_;
};

/// A world line (rho, alpha) measured in the robot frame as (rho, alpha) with rho >= 0.
/// Parameter blocks: pose (3), line (2).
///
/// In the robot frame the world line is (rho - x cos(alpha) - y sin(alpha), alpha - theta).
/// That pair and its negation (-rho', alpha' + pi) are the same line; the residual compares the
/// measurement with whichever of the two has the nearer angle, so a world line stored with a
/// negative rho, or seen from its far side, still gives a small residual.
class LineObservationResidual
{
 public:
  LineObservationResidual(const Eigen::Vector2d& measurement,
                          const Eigen::Matrix2d& sqrtInformation)
      : measurement_(measurement), sqrtInformation_(sqrtInformation)
  {
  }

  template <typename T>
  bool operator()(const T* pose, const T* line, T* residual) const
  {
    using std::cos;
    using std::sin;
    T rho = line[0] - pose[0] * cos(line[1]) - pose[1] * sin(line[1]);
    T alphaError = wrapAngle(line[1] - pose[2] - T(measurement_[1]));
    const double kHalfPi = 1.5707963267948966;
    if (alphaError > T(kHalfPi) || alphaError < T(-kHalfPi))
    {
      rho = -rho;
      alphaError = wrapAngle(alphaError + T(2.0 * kHalfPi));
    }
    const Eigen::Matrix<T, 2, 1> error(rho - T(measurement_[0]), alphaError);
    Eigen::Map<Eigen::Matrix<T, 2, 1>> whitened(residual);
    whitened = sqrtInformation_.cast<T>() * error;
    return true;
  }

  static ceres::CostFunction* create(const Eigen::Vector2d& measurement,
                                     const Eigen::Matrix2d& sqrtInformation)
  {
    return new ceres::AutoDiffCostFunction<LineObservationResidual, 2, 3, 2>(
        new LineObservationResidual(measurement, sqrtInformation));
  }

 private:
  Eigen::Vector2d measurement_;
  Eigen::Matrix2d sqrtInformation_;
};

}  // namespace sonarslam::smooth::detail
