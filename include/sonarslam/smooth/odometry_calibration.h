#pragma once
/// Calibration instead of tuning: the `[odometry_noise]` sigmas and the turn scale error of a
/// robot's odometry, estimated from one of its logs against a reference trajectory of the same
/// steps (the ground truth of a simulated or motion-captured log, or the smoother's estimate on
/// a real log without truth, corrected for what the smoother absorbs:
/// calibrateOdometryNoiseFromResiduals).

#include <sonarslam/core/pose.h>
#include <sonarslam/slam/odometry_noise.h>

#include <array>
#include <cstddef>
#include <stdexcept>
#include <vector>

namespace sonarslam::smooth
{
struct IncrementResidual;  // smoother.h

/// A sigma estimated from fewer effective degrees of freedom is kept at the prior's (from 20,
/// a sigma's relative standard error is 1 / sqrt(2 x 20) = 16 % or less).
inline constexpr double kMinDegreesOfFreedom = 20;

/// What calibrateOdometryNoise found.
struct OdometryCalibration
{
  /// The fitted model, all six sigmas (the floors from the increments too short for the
  /// per-metre and per-radian terms; its growth the prior's).
  slam::OdometryNoiseModel model;
  /// The odometry's turns are (1 + turnScaleError) times too small: the reference turns by
  /// dtheta (1 + turnScaleError) where the odometry says dtheta (the sign convention of the
  /// EKF's turn scale state, which estimates it online from 0).
  double turnScaleError = 0;
  /// Its standard error: the weighted least squares of the heading errors on the turns and the
  /// forward travel under the fitted sigmas (0 when the turns were not estimated).
  double turnScaleErrorSigma = 0;
  /// The odometry's heading drift per metre [rad/m]: the reference turns by c dx more than the
  /// odometry says over a forward increment dx (unequal wheel radii; the EKF's heading drift
  /// state, [slam] initial_sigma_heading_drift).
  double headingDrift = 0;
  /// False when the log turned too little (less than pi/2 in all) to estimate the turn terms:
  /// sigma_theta_per_rad and sigma_xy_per_rad are then the prior's and turnScaleError 0.
  bool turnsEstimated = true;
  /// Per sigma of the model (in the order of slam::kOdometrySigmaKeys): the effective degrees
  /// of freedom the errors gave it (the components it sets; against the smoother, the
  /// redundancy the fit left them), and whether it was estimated: below 20, or a turn term
  /// with too little turning, it is the prior's.
  std::array<double, slam::kOdometrySigmas> degreesOfFreedom{};
  std::array<bool, slam::kOdometrySigmas> estimated{};
  /// Odometry increments used: the steps minus one, less those of a robot standing still
  /// (no motion read, no error made: they say nothing about the noise).
  std::size_t increments = 0;
  double distanceM = 0;        ///< Path length of the odometry.
  double turnedRad = 0;        ///< Sum of |dtheta| of the odometry.
  /// Mean over the increments of e' S^-1 e (3 dof: 3 when the model fits the errors), with the
  /// prior model and with the fitted one, e the increment error after the turn scale and the
  /// heading drift; from the smoother's residuals, 3 x their sum over the sum of their
  /// redundancies.
  double normalisedErrorPrior = 0;
  double normalisedErrorFitted = 0;
};

/// Not enough motion in the log to estimate a parameter, or mismatched inputs.
struct CalibrationError : std::runtime_error
{
  using std::runtime_error::runtime_error;
};

/// `prior` in the form `growth` (itself when it has that form), equal to it per increment at
/// the median increment of `odometry`: an increment d long has sigma sigma_per_m d under
/// linear and sigma_per_m sqrt(d) under random_walk, so a per-metre sigma is multiplied by
/// sqrt(d) to a walk and divided by it to linear; the per-radian ones likewise at the median
/// turn of the increments whose heading sigma is mostly their turn's. To a walk, a
/// sigma_xy_per_rad of 0 becomes the floor sigma_xy_min at the median turn (the floor stood for
/// it), and the floors become the walk's noise over 1 mm driven and 1 mrad turned: a floor is
/// per increment and so grows with the rate, and fitted on one log it takes up the moving
/// increments' noise (at one rate and speed it explains them as well as the walk does). A log
/// without moving (turning) increments converts at 1 m (1 rad), where the two forms agree.
/// `sonarslam calibrate --growth` starts its fit from this.
slam::OdometryNoiseModel inGrowth(slam::OdometryNoiseModel prior, slam::OdometryNoiseGrowth growth,
                                  const std::vector<Pose2>& odometry);

/// Maximum-likelihood fit of the model of slam::OdometryNoiseModel in the prior's growth
/// (independent Gaussian errors per increment with the sigmas of slam::odometryIncrementSigmas,
/// linear or a random walk; inGrowth converts a prior of the other form) and of the turn scale
/// error to the errors of the odometry increments against the reference
/// increments (Ceres, as a gradient problem over log-sigmas). `odometry[k]` and `reference[k]`
/// are the poses of the same step k. Throws CalibrationError for different lengths, fewer than
/// 20 increments or less than 1 m of travel; with less than pi/2 turned the turn terms are
/// kept (see OdometryCalibration::turnsEstimated).
OdometryCalibration calibrateOdometryNoise(const std::vector<Pose2>& odometry,
                                           const std::vector<Pose2>& reference,
                                           const slam::OdometryNoiseModel& prior);

/// The same fit on a log without ground truth, from the smoother's residuals of its odometry
/// factors (smoothRun with SmootherResiduals; `odometry[k]` the odometry pose of step k). The
/// smoother's increments are fitted to the odometry and absorb a share h of each component's
/// error, so a residual of a component of variance sigma^2 has expected square sigma^2 (1 - h):
/// the fit solves the estimating equations of variance component estimation (the squares
/// e^2 / sigma^2 add up to the redundancies 1 - h, per parameter of the model), in which a
/// component the fit absorbed nearly whole weighs nearly nothing. The
/// smoother has no turn scale or heading drift: their systematic errors stay in the residuals,
/// in part (where the map holds the poses) or less (where the odometry alone carries them).
/// The model it was solved with should be the prior: iterate smoothing and fitting until the
/// fit stops moving (residual_calibration.h: calibrateFromSmoother). Throws CalibrationError as calibrateOdometryNoise.
OdometryCalibration calibrateOdometryNoiseFromResiduals(const std::vector<Pose2>& odometry,
                                                        const std::vector<IncrementResidual>& residuals,
                                                        const slam::OdometryNoiseModel& prior);

}  // namespace sonarslam::smooth
