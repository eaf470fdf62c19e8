#include <sonarslam/core/angle.h>
#include <sonarslam/smooth/odometry_calibration.h>
#include <sonarslam/smooth/smoother.h>

#include "likelihood_fit.h"

#include <ceres/autodiff_first_order_function.h>

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

namespace sonarslam::smooth
{
namespace
{
/// One odometry increment and its error against the reference, in the increment's start frame.
struct IncrementError
{
  double distance = 0, turn = 0;          ///< Of the odometry increment.
  double forward = 0;                     ///< Its forward component (robot frame x).
  /// Reference minus odometry (eTheta before the turn scale and the heading drift).
  double ex = 0, ey = 0, eTheta = 0;
  /// Redundancy numbers of the three components (SmootherResiduals): a component of variance
  /// sigma^2 has an error of expected square sigma^2 r; 1 against an exact reference (the truth).
  double rx = 1, ry = 1, rTheta = 1;
};

/// Parameters of the fit: the six sigmas in log space (so they stay positive), in the order
/// of slam::OdometryNoiseModel, the turn scale error and the heading drift per metre.
enum Parameter
{
  kLogXyPerM,
  kLogXyPerRad,
  kLogThetaPerRad,
  kLogThetaPerM,
  kLogXyMin,
  kLogThetaMin,
  kTurnScale,
  kHeadingDrift,
  kParameters
};
static_assert(kLogThetaMin + 1 == static_cast<int>(slam::kOdometrySigmas),
              "the sigmas come first, in the order of slam::kOdometrySigmaKeys");


/// Negative log-likelihood of the increment errors (constants dropped).
struct NegativeLogLikelihood
{
  const std::vector<IncrementError>* errors;
  slam::OdometryNoiseGrowth growth;

  template <typename T>
  bool operator()(const T* const p, T* cost) const
  {
    using std::exp;
    using std::log;
    const T a = exp(p[kLogXyPerM]), a4 = exp(p[kLogXyPerRad]);
    const T b = exp(p[kLogThetaPerRad]), c = exp(p[kLogThetaPerM]);
    const T xyMin = exp(p[kLogXyMin]), thetaMin = exp(p[kLogThetaMin]);
    T sum(0.0);
    for (const auto& e : *errors)
    {
      T sigmaXy, sigmaTheta;
      slam::odometryIncrementSigmas(growth, e.distance, e.turn, a, a4, b, c, xyMin, thetaMin,
                                    sigmaXy, sigmaTheta);
      const T eTheta = e.eTheta - p[kTurnScale] * e.turn - p[kHeadingDrift] * e.forward;
      // Two position components of sigma_xy and one heading component of sigma_theta, each
      // r log sigma + e^2 / (2 sigma^2): the negative log-likelihood of independent errors
      // against the truth (r = 1); against the smoother, whose residuals have expected squares
      // sigma^2 r, its stationary point is where the sum of e^2 / sigma^2 equals the sum of the
      // redundancies (the estimating equations of variance component estimation, stable where
      // the fit absorbed nearly all of a component: such components weigh r ~ 0 on both sides).
      sum += T(e.rx + e.ry) * log(sigmaXy) + T(e.ex * e.ex + e.ey * e.ey) / (T(2.0) * sigmaXy * sigmaXy) +
             T(e.rTheta) * log(sigmaTheta) + eTheta * eTheta / (T(2.0) * sigmaTheta * sigmaTheta);
    }
    cost[0] = sum;
    return true;
  }
};

double meanNormalisedError(const std::vector<IncrementError>& errors,
                           const slam::OdometryNoiseModel& model, double turnScaleError,
                           double headingDrift)
{
  double sum = 0, redundancy = 0;
  for (const auto& e : errors)
  {
    const double sigmaXy = model.sigmaXy(e.distance, e.turn), sigmaTheta = model.sigmaTheta(e.distance, e.turn);
    const double eTheta = e.eTheta - turnScaleError * e.turn - headingDrift * e.forward;
    sum += (e.ex * e.ex + e.ey * e.ey) / (sigmaXy * sigmaXy) + eTheta * eTheta / (sigmaTheta * sigmaTheta);
    redundancy += e.rx + e.ry + e.rTheta;
  }
  // Per increment of 3 components: 3 when the model fits (the sum of the redundancies is what
  // the squares add up to).
  return redundancy > 0 ? 3.0 * sum / redundancy : 0.0;
}

/// The effective degrees of freedom the errors give each of the six sigmas at `model` (in
/// the order of Parameter): over the components a sigma sets, their redundancies, shared by
/// the two terms of a sigma in proportion to their parts (of the sigma for `linear`, of the
/// variance for `random_walk`), or the floor's where the terms are below it. Against the truth,
/// the number of components it sets; against the smoother, what the fit left of them. A term
/// whose sigma is 0 gets none, and stays 0.
std::array<double, slam::kOdometrySigmas> degreesOfFreedom(const std::vector<IncrementError>& errors,
                                                           const slam::OdometryNoiseModel& model)
{
  const bool linear = model.growth == slam::OdometryNoiseGrowth::Linear;
  // The parts of a sigma's two terms, and the floor they are compared with, in the form's units.
  const auto part = [&](double sigma, double amount) {
    return linear ? sigma * amount : sigma * sigma * amount;
  };
  const auto share = [&](double redundancy, double first, double second, double floor, int firstK,
                         int secondK, int floorK, std::array<double, slam::kOdometrySigmas>& dof) {
    if (first + second >= (linear ? floor : floor * floor) && first + second > 0)
    {
      dof[firstK] += redundancy * first / (first + second);
      dof[secondK] += redundancy * second / (first + second);
    }
    else
      dof[floorK] += redundancy;
  };
  std::array<double, slam::kOdometrySigmas> dof{};
  for (const auto& e : errors)
  {
    const double turn = std::abs(e.turn);
    share(e.rx + e.ry, part(model.sigmaXyPerM, e.distance), part(model.sigmaXyPerRad, turn),
          model.sigmaXyMin, kLogXyPerM, kLogXyPerRad, kLogXyMin, dof);
    share(e.rTheta, part(model.sigmaThetaPerRad, turn), part(model.sigmaThetaPerM, e.distance),
          model.sigmaThetaMin, kLogThetaPerRad, kLogThetaPerM, kLogThetaMin, dof);
  }
  return dof;
}

/// log of a prior sigma, kept finite for a zero prior.
double logOf(double sigma) { return std::log(std::max(sigma, 1e-9)); }

/// Fits the model to increment errors (either source); `out` has the totals already.
void fit(const std::vector<IncrementError>& errors, const slam::OdometryNoiseModel& prior,
         OdometryCalibration& out);

}  // namespace

slam::OdometryNoiseModel inGrowth(slam::OdometryNoiseModel prior, slam::OdometryNoiseGrowth growth,
                                  const std::vector<Pose2>& odometry)
{
  if (prior.growth == growth) return prior;
  std::vector<double> distances, turns;
  for (std::size_t k = 1; k < odometry.size(); ++k)
  {
    const Pose2 d = between(odometry[k - 1], odometry[k]);
    const double distance = std::hypot(d.x, d.y), turn = std::abs(d.phi);
    if (distance > 1e-6) distances.push_back(distance);
    // The turns of the increments whose heading sigma is the turn's more than the distance's
    // (not the straight drive's small heading noise).
    const bool linear = prior.growth == slam::OdometryNoiseGrowth::Linear;
    const double perRadPart = prior.sigmaThetaPerRad * (linear ? turn : std::sqrt(turn));
    const double perMPart = prior.sigmaThetaPerM * (linear ? distance : std::sqrt(distance));
    if (turn > 1e-6 && perRadPart > perMPart) turns.push_back(turn);
  }
  const auto median = [](std::vector<double> v) {
    if (v.empty()) return 1.0;  // no such increments: the two forms agree at 1
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  // linear -> random_walk multiplies by sqrt(d), the other way divides.
  const bool toWalk = growth == slam::OdometryNoiseGrowth::RandomWalk;
  const double perM = toWalk ? std::sqrt(median(distances)) : 1.0 / std::sqrt(median(distances));
  const double perRad = toWalk ? std::sqrt(median(turns)) : 1.0 / std::sqrt(median(turns));
  prior.growth = growth;
  prior.sigmaXyPerM *= perM;
  prior.sigmaThetaPerM *= perM;
  prior.sigmaThetaPerRad *= perRad;
  prior.sigmaXyPerRad *= perRad;
  if (toWalk)
  {
    // A linear prior without a turn's position noise let the floor stand for it: the walk
    // starts with the floor's sigma at the median turn.
    if (prior.sigmaXyPerRad == 0) prior.sigmaXyPerRad = prior.sigmaXyMin / std::sqrt(median(turns));
    // The floors are a standing robot's, and a floor per increment grows with the rate: the
    // walk's are the noise of 1 mm driven and of 1 mrad turned, below the increments of any
    // usual rate (fitted on one log, a floor takes up the moving increments' noise, which at
    // one rate and speed it explains as well as the walk does).
    // (A prior without the term keeps its floor: a floor must be positive.)
    if (prior.sigmaXyPerM > 0) prior.sigmaXyMin = prior.sigmaXyPerM * std::sqrt(1e-3);
    if (prior.sigmaThetaPerRad > 0) prior.sigmaThetaMin = prior.sigmaThetaPerRad * std::sqrt(1e-3);
  }
  return prior;
}

OdometryCalibration calibrateOdometryNoise(const std::vector<Pose2>& odometry,
                                           const std::vector<Pose2>& reference,
                                           const slam::OdometryNoiseModel& prior)
{
  if (odometry.size() != reference.size())
    throw CalibrationError("the odometry has " + std::to_string(odometry.size()) +
                           " poses and the reference " + std::to_string(reference.size()) +
                           ": they must be the poses of the same steps");
  if (odometry.size() < 21)
    throw CalibrationError("only " + std::to_string(odometry.size()) +
                           " steps: at least 21 are needed to estimate the odometry noise");

  OdometryCalibration out;
  std::vector<IncrementError> errors;
  errors.reserve(odometry.size() - 1);
  for (std::size_t k = 1; k < odometry.size(); ++k)
  {
    const Pose2 measured = between(odometry[k - 1], odometry[k]);
    const Pose2 actual = between(reference[k - 1], reference[k]);
    IncrementError e;
    e.distance = std::hypot(measured.x, measured.y);
    e.turn = measured.phi;
    e.forward = measured.x;
    e.ex = actual.x - measured.x;
    e.ey = actual.y - measured.y;
    e.eTheta = wrapToPi(actual.phi - measured.phi);
    if (!std::isfinite(e.ex + e.ey + e.eTheta + e.distance + e.turn))
      throw CalibrationError("step " + std::to_string(k) + ": a pose is not finite");
    out.distanceM += e.distance;
    out.turnedRad += std::abs(e.turn);
    // A robot standing still reads no motion and makes no error: such steps say nothing about
    // the noise, and would pull the floors to zero.
    if (e.distance < 1e-6 && std::abs(e.turn) < 1e-6 && std::abs(e.ex) + std::abs(e.ey) < 1e-9 &&
        std::abs(e.eTheta) < 1e-9)
      continue;
    errors.push_back(e);
  }
  fit(errors, prior, out);
  return out;
}

OdometryCalibration calibrateOdometryNoiseFromResiduals(const std::vector<Pose2>& odometry,
                                                        const std::vector<IncrementResidual>& residuals,
                                                        const slam::OdometryNoiseModel& prior)
{
  if (odometry.size() < 21)
    throw CalibrationError("only " + std::to_string(odometry.size()) +
                           " steps: at least 21 are needed to estimate the odometry noise");
  OdometryCalibration out;
  std::vector<IncrementError> errors;
  errors.reserve(residuals.size());
  for (const IncrementResidual& r : residuals)
  {
    if (r.step == 0 || r.step >= odometry.size())
      throw CalibrationError("a residual of step " + std::to_string(r.step) + " of a run of " +
                             std::to_string(odometry.size()) + " steps");
    const Pose2 measured = between(odometry[r.step - 1], odometry[r.step]);
    IncrementError e;
    e.distance = std::hypot(measured.x, measured.y);
    e.turn = measured.phi;
    e.forward = measured.x;
    e.ex = r.error.x(), e.ey = r.error.y(), e.eTheta = r.error.z();
    e.rx = r.redundancy.x(), e.ry = r.redundancy.y(), e.rTheta = r.redundancy.z();
    if (!std::isfinite(e.ex + e.ey + e.eTheta + e.rx + e.ry + e.rTheta + e.distance + e.turn))
      throw CalibrationError("step " + std::to_string(r.step) + ": a residual is not finite");
    out.distanceM += e.distance;
    out.turnedRad += std::abs(e.turn);
    // A robot standing still: the smoother holds it there (the floors' tiny sigmas), and its
    // residuals would pull the floors to zero.
    if (e.distance < 1e-6 && std::abs(e.turn) < 1e-6) continue;
    errors.push_back(e);
  }
  fit(errors, prior, out);
  return out;
}

namespace
{
void fit(const std::vector<IncrementError>& errors, const slam::OdometryNoiseModel& prior,
         OdometryCalibration& out)
{
  if (errors.size() < 20)
    throw CalibrationError("only " + std::to_string(errors.size()) +
                           " increments with motion: at least 20 are needed");
  out.increments = errors.size();
  // The likelihood grows without bound as a sigma shrinks onto errors that are all zero.
  const bool anyError = std::any_of(errors.begin(), errors.end(), [](const IncrementError& e) {
    return std::abs(e.ex) + std::abs(e.ey) + std::abs(e.eTheta) > 1e-12;
  });
  if (!anyError)
    throw CalibrationError("the reference trajectory equals the odometry: no error to fit");
  if (out.distanceM < 1.0)
    throw CalibrationError("the odometry travels " + std::to_string(out.distanceM) +
                           " m: at least 1 m is needed to estimate the per-metre sigmas");
  out.turnsEstimated = out.turnedRad >= M_PI / 2;

  // The likelihood is not convex: started from the prior with a zero turn scale, the solver can
  // explain a large turn scale error as turn noise instead (pioneer_office seed 8: -0.95 and
  // sigma_theta_per_rad 0.22). Start from the weighted least-squares turn scale and heading
  // drift under the prior's sigmas, which the heading errors of the turns and of the forward
  // travel determine nearly alone (the drift alone when the log turned too little).
  Eigen::Matrix2d normal = Eigen::Matrix2d::Zero();
  Eigen::Vector2d weighted = Eigen::Vector2d::Zero();
  for (const auto& e : errors)
  {
    const double sigma = prior.sigmaTheta(e.distance, e.turn);
    const Eigen::Vector2d row(out.turnsEstimated ? e.turn : 0.0, e.forward);
    normal += row * row.transpose() / (sigma * sigma);
    weighted += row * e.eTheta / (sigma * sigma);
  }
  if (!out.turnsEstimated) normal(0, 0) = 1.0;  // s held at 0
  if (normal(1, 1) <= 0) normal(1, 1) = 1.0;     // no forward travel: no drift to see
  const Eigen::Vector2d initial = normal.ldlt().solve(weighted);
  double parameters[kParameters] = {logOf(prior.sigmaXyPerM),  logOf(prior.sigmaXyPerRad),
                                    logOf(prior.sigmaThetaPerRad),
                                    logOf(prior.sigmaThetaPerM), logOf(prior.sigmaXyMin),
                                    logOf(prior.sigmaThetaMin), initial.x(),
                                    initial.y()};
  auto* function = new ceres::AutoDiffFirstOrderFunction<NegativeLogLikelihood, kParameters>(
      new NegativeLogLikelihood{&errors, prior.growth});
  // Without enough turning the turn terms stay as given (the prior's sigma, no scale error);
  // a sigma the errors say too little about stays the prior's (against the smoother, one whose
  // components the fit absorbed: fitted anyway, it drifts to 0 over the rounds, the fit
  // trusting the odometry more as it shrinks).
  std::vector<int> held;
  // The turn terms: sigma_theta_per_rad, sigma_xy_per_rad and the turn scale.
  const auto turnTerm = [](int k) { return k == kLogThetaPerRad || k == kLogXyPerRad; };
  if (!out.turnsEstimated) held = {kLogThetaPerRad, kLogXyPerRad, kTurnScale};
  out.degreesOfFreedom = degreesOfFreedom(errors, prior);
  for (int k = 0; k < static_cast<int>(slam::kOdometrySigmas); ++k)
  {
    const bool unturned = turnTerm(k) && !out.turnsEstimated;  // held above
    out.estimated[k] = out.degreesOfFreedom[k] >= kMinDegreesOfFreedom && !unturned;
    if (!out.estimated[k] && !unturned) held.push_back(k);
  }
  detail::minimiseNegativeLogLikelihood(function, parameters, kParameters, held, "odometry noise");

  // A sigma held is the prior's exactly (not exp(log) of it).
  const auto sigma = [&](int k, double priorValue) {
    return out.estimated[k] ? std::exp(parameters[k]) : priorValue;
  };
  out.model = prior;
  out.model.sigmaXyPerM = sigma(kLogXyPerM, prior.sigmaXyPerM);
  out.model.sigmaXyPerRad = sigma(kLogXyPerRad, prior.sigmaXyPerRad);
  out.model.sigmaThetaPerRad = sigma(kLogThetaPerRad, prior.sigmaThetaPerRad);
  out.model.sigmaThetaPerM = sigma(kLogThetaPerM, prior.sigmaThetaPerM);
  out.model.sigmaXyMin = sigma(kLogXyMin, prior.sigmaXyMin);
  out.model.sigmaThetaMin = sigma(kLogThetaMin, prior.sigmaThetaMin);
  out.turnScaleError = parameters[kTurnScale];
  out.headingDrift = parameters[kHeadingDrift];
  if (out.turnsEstimated)
  {
    // The covariance of (s, c) from the heading errors, each weighed by its fitted variance
    // and its redundancy (the share of it that is the odometry's own).
    Eigen::Matrix2d information = Eigen::Matrix2d::Zero();
    for (const auto& e : errors)
    {
      const double sigma = out.model.sigmaTheta(e.distance, e.turn);
      const Eigen::Vector2d row(e.turn, e.forward);
      information += e.rTheta * row * row.transpose() / (sigma * sigma);
    }
    if (information(1, 1) <= 0) information(1, 1) = 1.0;  // no forward travel: c says nothing
    out.turnScaleErrorSigma = std::sqrt(information.inverse()(0, 0));
  }
  out.normalisedErrorPrior = meanNormalisedError(errors, prior, 0.0, 0.0);
  out.normalisedErrorFitted =
      meanNormalisedError(errors, out.model, out.turnScaleError, out.headingDrift);
}
}  // namespace

}  // namespace sonarslam::smooth
