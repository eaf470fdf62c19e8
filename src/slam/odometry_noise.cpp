#include <sonarslam/slam/odometry_noise.h>

#include <algorithm>
#include <cmath>

namespace sonarslam::slam
{
double OdometryNoiseModel::sigmaXy(double distance) const
{
  return std::max(sigmaXyMin, sigmaXyPerM * distance);
}

double OdometryNoiseModel::sigmaTheta(double distance, double dtheta) const
{
  return std::max(sigmaThetaMin, sigmaThetaPerRad * std::abs(dtheta) + sigmaThetaPerM * distance);
}

Eigen::Matrix3d OdometryNoiseModel::incrementCovariance(double dx, double dy, double dtheta) const
{
  const double distance = std::hypot(dx, dy);
  const double sxy = sigmaXy(distance), sth = sigmaTheta(distance, dtheta);
  return Eigen::Vector3d(sxy * sxy, sxy * sxy, sth * sth).asDiagonal();
}

}  // namespace sonarslam::slam
