#pragma once
// The smooth tests' odometry models: linear, with no position noise per radian turned (the
// floor stands for it), each term stated, so that a test does not depend on the defaults.

#include <sonarslam/slam/odometry_noise.h>

namespace sonarslam::smooth::testing
{
inline slam::OdometryNoiseModel linearOdometryModel(double xyPerM, double thetaPerRad, double thetaPerM,
                                                    double xyMin, double thetaMin)
{
  slam::OdometryNoiseModel model;
  model.growth = slam::OdometryNoiseGrowth::Linear;
  model.sigmaXyPerM = xyPerM;
  model.sigmaXyPerRad = 0.0;
  model.sigmaThetaPerRad = thetaPerRad;
  model.sigmaThetaPerM = thetaPerM;
  model.sigmaXyMin = xyMin;
  model.sigmaThetaMin = thetaMin;
  return model;
}

}  // namespace sonarslam::smooth::testing
