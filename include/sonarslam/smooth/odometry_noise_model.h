#pragma once
/// The covariance of an odometry increment, as the smoother's odometry factors weigh it.

#include <sonarslam/core/pose.h>

#include <Eigen/Core>
#include <mrpt/config/CLoadableOptions.h>

namespace sonarslam::smooth
{
/// Odometry noise that grows with the distance driven and the angle turned:
///
///     sigma_xy    = max(sigma_xy_min,    sigma_xy_per_m * d)
///     sigma_theta = max(sigma_theta_min, sigma_theta_per_rad * |dtheta| + sigma_theta_per_m * d)
///
/// for an increment of length d and turn dtheta, independent in x, y (of the increment's start
/// frame) and theta. The INI section (`[odometry_noise]`) belongs to the slam stage, which
/// predicts with the same model; the smoother reads only these five keys (keeping the defaults
/// below when absent) and leaves any other key of that section to the slam stage, so it does
/// not reject unknown keys there.
struct OdometryNoiseModel : public mrpt::config::CLoadableOptions
{
  double sigmaXyPerM = 0.02;       ///< sigma_xy_per_m: metres of position noise per metre.
  double sigmaThetaPerRad = 0.02;  ///< sigma_theta_per_rad: radians per radian turned.
  double sigmaThetaPerM = 0.0175;  ///< sigma_theta_per_m: radians of heading noise per metre.
  double sigmaXyMin = 0.001;       ///< sigma_xy_min: floor for short increments (m).
  double sigmaThetaMin = 0.0005;   ///< sigma_theta_min: floor for short increments (rad).

  void loadFromConfigFile(const mrpt::config::CConfigFileBase& source,
                          const std::string& section) override;
  void saveToConfigFile(mrpt::config::CConfigFileBase& target,
                        const std::string& section) const override;

  /// Covariance of the increment (dx, dy, dtheta), in the increment's start frame.
  Eigen::Matrix3d covariance(const Pose2& increment) const;
};

}  // namespace sonarslam::smooth
