#pragma once
/// The odometry noise model shared by the EKF's prediction, the offline smoother and the
/// calibration's likelihood.

#include <sonarslam/core/enum_names.h>

#include <Eigen/Core>

#include <array>
#include <cmath>
#include <cstddef>

namespace sonarslam::slam
{
/// How an increment's sigma grows with its length (`[odometry_noise] growth`).
enum class OdometryNoiseGrowth
{
  /// sigma = sigma_per_m * d: the sigma of one increment in proportion to its length. The
  /// variance of a metre driven in n increments is sigma_per_m^2 / n, so the model holds at
  /// the log rate and speed its sigmas were measured at only (home_like's odometry alone,
  /// calibrated at 10 Hz, run at 5 / 10 / 20 Hz: Monte-Carlo NEES 1.78 / 3.05 / 5.06, band
  /// 2.36-3.72; docs/calibration.md "The noise's growth").
  Linear,
  /// sigma^2 = sigma_per_m^2 * d: a random walk, the variances of the increments add up to
  /// sigma_per_m^2 per metre however the path is cut, as for wheel slip that is independent from
  /// one stretch of floor to the next. sigma_per_m is the sigma of one metre driven (and
  /// sigma_theta_per_rad of one radian turned); the model holds at any rate (3.16 / 3.04 /
  /// 3.27).
  RandomWalk
};

/// `[odometry_noise] growth`.
inline constexpr EnumNames<OdometryNoiseGrowth, 2> kOdometryNoiseGrowthNames{
    {{"linear", OdometryNoiseGrowth::Linear}, {"random_walk", OdometryNoiseGrowth::RandomWalk}}};

/// The two sigmas of an increment of length `distance` turning `turn`, for doubles and Ceres
/// Jets alike (the calibration fits the six parameters through this one function):
///
///     linear:       sigma_xy    = xyPerM d + xyPerRad |turn|
///                   sigma_theta = thetaPerRad |turn| + thetaPerM d
///     random_walk:  sigma_xy    = sqrt(xyPerM^2 d + xyPerRad^2 |turn|)
///                   sigma_theta = sqrt(thetaPerRad^2 |turn| + thetaPerM^2 d)
///
/// each at least its floor (xyMin, thetaMin). xyPerRad is the position noise of turning (a
/// turn in place slips the wheels too; Thrun's alpha_4), which the floor stood for before it
/// was a parameter: a floor per increment grows with the rate.
template <typename T>
void odometryIncrementSigmas(OdometryNoiseGrowth growth, double distance, double turn, const T& xyPerM,
                             const T& xyPerRad, const T& thetaPerRad, const T& thetaPerM,
                             const T& xyMin, const T& thetaMin, T& sigmaXy, T& sigmaTheta)
{
  using std::sqrt;
  const double d = distance, a = std::abs(turn);
  if (growth == OdometryNoiseGrowth::Linear)
  {
    sigmaXy = xyPerM * d + xyPerRad * a;
    sigmaTheta = thetaPerRad * a + thetaPerM * d;
  }
  else
  {
    // At the floor or below, the floor (sqrt's derivative at 0 would make a Jet infinite).
    const T xy = xyPerM * xyPerM * d + xyPerRad * xyPerRad * a;
    sigmaXy = xy > xyMin * xyMin ? T(sqrt(xy)) : xyMin;
    const T theta = thetaPerRad * thetaPerRad * a + thetaPerM * thetaPerM * d;
    sigmaTheta = theta > thetaMin * thetaMin ? T(sqrt(theta)) : thetaMin;
  }
  if (sigmaXy < xyMin) sigmaXy = xyMin;
  if (sigmaTheta < thetaMin) sigmaTheta = thetaMin;
}

/// The sigmas of OdometryNoiseModel by their INI keys, in the order of its members: the
/// kOdometryGrowingSigmas that grow with the motion, then the two floors.
inline constexpr std::size_t kOdometrySigmas = 6;
inline constexpr std::size_t kOdometryGrowingSigmas = 4;
inline constexpr const char* kOdometrySigmaKeys[kOdometrySigmas] = {
    "sigma_xy_per_m", "sigma_xy_per_rad", "sigma_theta_per_rad", "sigma_theta_per_m",
    "sigma_xy_min",   "sigma_theta_min"};

/// Noise of one odometry increment that grows with the distance driven and the angle turned
/// (odometryIncrementSigmas), independent in x, y (of the increment's start frame) and theta.
/// The INI section is `[odometry_noise]` (see OdometryNoiseOptions); the defaults equal those of
/// config/default.ini.
struct OdometryNoiseModel
{
  // The defaults are what the simulated home_like odometry does per 0.1 s step (measured
  // against truth over five seeds, see config/default.ini): 1.5 cm straight steps err by
  // 4.4e-5 m along and 2.2e-4 rad in heading; 1.5-degree turn-in-place steps by 2.6e-5 m and
  // 1.3e-4 rad about a mean of 1.3e-4 rad, the systematic 0.5 % wheelbase error, which is
  // not noise: EkfSlamFilter estimates it (its turn scale state).
  OdometryNoiseGrowth growth = OdometryNoiseGrowth::Linear;  ///< growth.
  double sigmaXyPerM = 0.003;      ///< sigma_xy_per_m: metres of position noise per metre.
  /// sigma_xy_per_rad: metres of position noise per radian turned (0: the floor stands for it).
  double sigmaXyPerRad = 0.0;
  /// sigma_theta_per_rad: radians per radian turned, the random part only (1.3e-4 / 0.026).
  double sigmaThetaPerRad = 0.005;
  double sigmaThetaPerM = 0.015;   ///< sigma_theta_per_m: radians of heading noise per metre.
  double sigmaXyMin = 0.00003;     ///< sigma_xy_min: floor for short increments (m).
  double sigmaThetaMin = 0.0001;   ///< sigma_theta_min: floor for short increments (rad).

  /// Standard deviation of each position component of an increment turning `dtheta` over
  /// `distance`.
  double sigmaXy(double distance, double dtheta) const;
  /// Standard deviation of the heading change of an increment turning `dtheta` over `distance`.
  double sigmaTheta(double distance, double dtheta) const;
  /// The six sigmas in the order of kOdometrySigmaKeys.
  std::array<double, kOdometrySigmas> sigmas() const
  {
    return {sigmaXyPerM, sigmaXyPerRad, sigmaThetaPerRad, sigmaThetaPerM, sigmaXyMin, sigmaThetaMin};
  }
  /// Covariance of the increment (dx, dy, dtheta), in the increment's start frame.
  Eigen::Matrix3d incrementCovariance(double dx, double dy, double dtheta) const;
};

}  // namespace sonarslam::slam
