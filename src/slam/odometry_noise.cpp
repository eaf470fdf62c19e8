#include <sonarslam/slam/odometry_noise.h>

#include <cmath>

namespace sonarslam::slam
{
double OdometryNoiseModel::sigmaXy(double distance, double dtheta) const
{
  double sxy, sth;
  odometryIncrementSigmas(growth, distance, dtheta, sigmaXyPerM, sigmaXyPerRad, sigmaThetaPerRad, sigmaThetaPerM,
                          sigmaXyMin, sigmaThetaMin, sxy, sth);
  return sxy;
}

double OdometryNoiseModel::sigmaTheta(double distance, double dtheta) const
{
  double sxy, sth;
  odometryIncrementSigmas(growth, distance, dtheta, sigmaXyPerM, sigmaXyPerRad, sigmaThetaPerRad, sigmaThetaPerM,
                          sigmaXyMin, sigmaThetaMin, sxy, sth);
  return sth;
}

Eigen::Matrix3d OdometryNoiseModel::incrementCovariance(double dx, double dy, double dtheta) const
{
  double sxy, sth;
  odometryIncrementSigmas(growth, std::hypot(dx, dy), dtheta, sigmaXyPerM, sigmaXyPerRad,
                          sigmaThetaPerRad, sigmaThetaPerM, sigmaXyMin, sigmaThetaMin, sxy, sth);
  return Eigen::Vector3d(sxy * sxy, sxy * sxy, sth * sth).asDiagonal();
}

}  // namespace sonarslam::slam
