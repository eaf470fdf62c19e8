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
  // The defaults are what the simulated home_like odometry does per 0.1 s step (measured
  // against truth over five seeds, see config/default.ini): 1.5 cm straight steps err by
  // 4.4e-5 m along and 2.2e-4 rad in heading; 1.5-degree turn-in-place steps by 2.6e-5 m and
  // 1.3e-4 rad about a mean of 1.3e-4 rad, the systematic 0.5 % wheelbase error, which is
  // not noise: EkfSlamFilter estimates it (its turn scale state).
  double sigmaXyPerM = 0.003;      ///< sigma_xy_per_m: metres of position noise per metre.
  /// sigma_theta_per_rad: radians per radian turned, the random part only (1.3e-4 / 0.026).
  double sigmaThetaPerRad = 0.005;
  double sigmaThetaPerM = 0.015;   ///< sigma_theta_per_m: radians of heading noise per metre.
  double sigmaXyMin = 0.00003;     ///< sigma_xy_min: floor for short increments (m).
  double sigmaThetaMin = 0.0001;   ///< sigma_theta_min: floor for short increments (rad).

  /// Standard deviation of each position component of an increment of length `distance`.
  double sigmaXy(double distance) const;
  /// Standard deviation of the heading change of an increment turning `dtheta` over `distance`.
  double sigmaTheta(double distance, double dtheta) const;
  /// Covariance of the increment (dx, dy, dtheta), in the increment's start frame.
  Eigen::Matrix3d incrementCovariance(double dx, double dy, double dtheta) const;
};

}  // namespace sonarslam::slam
