#pragma once
/// The odometry noise model shared by the EKF's prediction and the offline smoother.

#include <Eigen/Core>

namespace sonarslam::slam
{
/// Noise of one odometry increment that grows with the distance driven and the angle turned:
///
///     sigma_xy    = max(sigma_xy_min,    sigma_xy_per_m * d)
///     sigma_theta = max(sigma_theta_min, sigma_theta_per_rad * |dtheta| + sigma_theta_per_m * d)
///
/// for an increment of length d and turn dtheta, independent in x, y (of the increment's start
/// frame) and theta. The INI section is `[odometry_noise]` (see OdometryNoiseOptions); the
/// defaults equal those of config/default.ini and of the smoother's copy of this model.
struct OdometryNoiseModel
{
  double sigmaXyPerM = 0.02;       ///< sigma_xy_per_m: metres of position noise per metre.
  double sigmaThetaPerRad = 0.02;  ///< sigma_theta_per_rad: radians per radian turned.
  double sigmaThetaPerM = 0.0175;  ///< sigma_theta_per_m: radians of heading noise per metre.
  double sigmaXyMin = 0.001;       ///< sigma_xy_min: floor for short increments (m).
  double sigmaThetaMin = 0.0005;   ///< sigma_theta_min: floor for short increments (rad).

  /// Standard deviation of each position component of an increment of length `distance`.
  double sigmaXy(double distance) const;
  /// Standard deviation of the heading change of an increment turning `dtheta` over `distance`.
  double sigmaTheta(double distance, double dtheta) const;
  /// Covariance of the increment (dx, dy, dtheta), in the increment's start frame.
  Eigen::Matrix3d incrementCovariance(double dx, double dy, double dtheta) const;
};

}  // namespace sonarslam::slam
