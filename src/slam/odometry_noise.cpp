#include <sonarslam/slam/odometry_noise.h>

#include <cmath>
#include <utility>

namespace sonarslam::slam
{
namespace
{
/// (sigma_xy, sigma_theta) of an increment under `m`.
std::pair<double, double> sigmasOf(const OdometryNoiseModel& m, double distance, double dtheta)
{
  double sxy, sth;
  odometryIncrementSigmas(m.growth, distance, dtheta, m.sigmaXyPerM, m.sigmaXyPerRad,
                          m.sigmaThetaPerRad, m.sigmaThetaPerM, m.sigmaXyMin, m.sigmaThetaMin, sxy,
                          sth);
  return {sxy, sth};
}
}  // namespace

double OdometryNoiseModel::sigmaXy(double distance, double dtheta) const
{
  return sigmasOf(*this, distance, dtheta).first;
}

double OdometryNoiseModel::sigmaTheta(double distance, double dtheta) const
{
  return sigmasOf(*this, distance, dtheta).second;
}

Eigen::Matrix3d OdometryNoiseModel::incrementCovariance(double dx, double dy, double dtheta) const
{
  const auto [sxy, sth] = sigmasOf(*this, std::hypot(dx, dy), dtheta);
  return Eigen::Vector3d(sxy * sxy, sxy * sxy, sth * sth).asDiagonal();
}

}  // namespace sonarslam::slam
