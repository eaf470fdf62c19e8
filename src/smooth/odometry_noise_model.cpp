#include <mrpt/config/CConfigFileBase.h>
#include <sonarslam/core/option_reader.h>
#include <sonarslam/smooth/odometry_noise_model.h>

#include <algorithm>
#include <cmath>

namespace sonarslam::smooth
{
void OdometryNoiseModel::loadFromConfigFile(const mrpt::config::CConfigFileBase& source,
                                            const std::string& section)
{
  // The section is the slam stage's: read our keys strictly (type and range) but leave the
  // rejection of unknown keys to the slam stage's own options, which know all of them.
  OptionReader in(source, section);
  sigmaXyPerM = in.real("sigma_xy_per_m", sigmaXyPerM, 0.0, 10.0);
  sigmaThetaPerRad = in.real("sigma_theta_per_rad", sigmaThetaPerRad, 0.0, 10.0);
  sigmaThetaPerM = in.real("sigma_theta_per_m", sigmaThetaPerM, 0.0, 10.0);
  sigmaXyMin = in.real("sigma_xy_min", sigmaXyMin, 1e-9, 10.0);
  sigmaThetaMin = in.real("sigma_theta_min", sigmaThetaMin, 1e-9, 10.0);
}

void OdometryNoiseModel::saveToConfigFile(mrpt::config::CConfigFileBase& target,
                                          const std::string& section) const
{
  target.write(section, "sigma_xy_per_m", sigmaXyPerM);
  target.write(section, "sigma_theta_per_rad", sigmaThetaPerRad);
  target.write(section, "sigma_theta_per_m", sigmaThetaPerM);
  target.write(section, "sigma_xy_min", sigmaXyMin);
  target.write(section, "sigma_theta_min", sigmaThetaMin);
}

Eigen::Matrix3d OdometryNoiseModel::covariance(const Pose2& increment) const
{
  const double distance = std::hypot(increment.x, increment.y);
  const double sigmaXy = std::max(sigmaXyMin, sigmaXyPerM * distance);
  const double sigmaTheta =
      std::max(sigmaThetaMin, sigmaThetaPerRad * std::abs(increment.phi) + sigmaThetaPerM * distance);
  return Eigen::Vector3d(sigmaXy * sigmaXy, sigmaXy * sigmaXy, sigmaTheta * sigmaTheta)
      .asDiagonal();
}

}  // namespace sonarslam::smooth
