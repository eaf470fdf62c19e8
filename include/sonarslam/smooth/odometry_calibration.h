#pragma once
/// Calibration instead of tuning: the `[odometry_noise]` sigmas and the turn scale error of a
/// robot's odometry, estimated from one of its logs against a reference trajectory of the same
/// steps (the ground truth of a simulated or motion-captured log, or the smoother's estimate on
/// a real log without truth).

#include <sonarslam/core/pose.h>
#include <sonarslam/slam/odometry_noise.h>

#include <cstddef>
#include <stdexcept>
#include <vector>

namespace sonarslam::smooth
{
/// What calibrateOdometryNoise found.
struct OdometryCalibration
{
  /// The fitted model, all five sigmas (the floors from the increments too short for the
  /// per-metre and per-radian terms, such as the slip of a turn in place).
  slam::OdometryNoiseModel model;
  /// The odometry's turns are (1 + turnScaleError) times too small: the reference turns by
  /// dtheta (1 + turnScaleError) where the odometry says dtheta (the sign convention of the
  /// EKF's turn scale state, which estimates it online from 0).
  double turnScaleError = 0;
  /// The odometry's heading drift per metre [rad/m]: the reference turns by c dx more than the
  /// odometry says over a forward increment dx (unequal wheel radii; the EKF's heading drift
  /// state, [slam] initial_sigma_heading_drift).
  double headingDrift = 0;
  /// False when the log turned too little (less than pi/2 in all) to estimate the turn terms:
  /// sigma_theta_per_rad is then the prior's and turnScaleError 0.
  bool turnsEstimated = true;
  /// Odometry increments used: the steps minus one, less those of a robot standing still
  /// (no motion read, no error made: they say nothing about the noise).
  std::size_t increments = 0;
  double distanceM = 0;        ///< Path length of the odometry.
  double turnedRad = 0;        ///< Sum of |dtheta| of the odometry.
  /// Mean over the increments of e' S^-1 e (3 dof: 3 when the model fits the errors), with the
  /// prior model and with the fitted one, e the increment error after the turn scale and the
  /// heading drift.
  double normalisedErrorPrior = 0;
  double normalisedErrorFitted = 0;
};

/// Not enough motion in the log to estimate a parameter, or mismatched inputs.
struct CalibrationError : std::runtime_error
{
  using std::runtime_error::runtime_error;
};

/// Maximum-likelihood fit of the model of slam::OdometryNoiseModel (independent Gaussian
/// errors per increment, sigma_xy = max(floor, a d), sigma_theta = max(floor, b |dtheta| + c d))
/// and of the turn scale error to the errors of the odometry increments against the reference
/// increments (Ceres, as a gradient problem over log-sigmas). `odometry[k]` and `reference[k]`
/// are the poses of the same step k. Throws CalibrationError for different lengths, fewer than
/// 20 increments or less than 1 m of travel; with less than pi/2 turned the turn terms are
/// kept (see OdometryCalibration::turnsEstimated).
OdometryCalibration calibrateOdometryNoise(const std::vector<Pose2>& odometry,
                                           const std::vector<Pose2>& reference,
                                           const slam::OdometryNoiseModel& prior);

}  // namespace sonarslam::smooth
