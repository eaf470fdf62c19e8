#include <sonarslam/core/angle.h>
#include <sonarslam/smooth/odometry_calibration.h>

#include <ceres/autodiff_first_order_function.h>
#include <ceres/gradient_problem.h>
#include <ceres/gradient_problem_solver.h>
#include <ceres/manifold.h>

#include <Eigen/Dense>

#include <algorithm>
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
};

/// The model's two sigmas of one increment, for doubles and Ceres Jets alike.
/// sigma_xy = max(xyMin, a d), sigma_theta = max(thetaMin, b |dtheta| + c d).
template <typename T>
void incrementSigmas(const IncrementError& e, const T& a, const T& b, const T& c, const T& xyMin,
                     const T& thetaMin, T& sigmaXy, T& sigmaTheta)
{
  sigmaXy = a * e.distance;
  if (sigmaXy < xyMin) sigmaXy = xyMin;
  sigmaTheta = b * std::abs(e.turn) + c * e.distance;
  if (sigmaTheta < thetaMin) sigmaTheta = thetaMin;
}

/// Parameters of the fit: the five sigmas in log space (so they stay positive), in the order
/// of slam::OdometryNoiseModel, the turn scale error and the heading drift per metre.
enum Parameter
{
  kLogXyPerM,
  kLogThetaPerRad,
  kLogThetaPerM,
  kLogXyMin,
  kLogThetaMin,
  kTurnScale,
  kHeadingDrift,
  kParameters
};

/// Negative log-likelihood of the increment errors (constants dropped).
struct NegativeLogLikelihood
{
  const std::vector<IncrementError>* errors;

  template <typename T>
  bool operator()(const T* const p, T* cost) const
  {
    using std::exp;
    using std::log;
    const T a = exp(p[kLogXyPerM]), b = exp(p[kLogThetaPerRad]), c = exp(p[kLogThetaPerM]);
    const T xyMin = exp(p[kLogXyMin]), thetaMin = exp(p[kLogThetaMin]);
    T sum(0.0);
    for (const auto& e : *errors)
    {
      T sigmaXy, sigmaTheta;
      incrementSigmas(e, a, b, c, xyMin, thetaMin, sigmaXy, sigmaTheta);
      const T eTheta = e.eTheta - p[kTurnScale] * e.turn - p[kHeadingDrift] * e.forward;
      // Two position components of sigma_xy and one heading component of sigma_theta.
      sum += T(2.0) * log(sigmaXy) + T(e.ex * e.ex + e.ey * e.ey) / (T(2.0) * sigmaXy * sigmaXy) +
             log(sigmaTheta) + eTheta * eTheta / (T(2.0) * sigmaTheta * sigmaTheta);
    }
    cost[0] = sum;
    return true;
  }
};

double meanNormalisedError(const std::vector<IncrementError>& errors,
                           const slam::OdometryNoiseModel& model, double turnScaleError,
                           double headingDrift)
{
  double sum = 0;
  for (const auto& e : errors)
  {
    double sigmaXy, sigmaTheta;
    incrementSigmas(e, model.sigmaXyPerM, model.sigmaThetaPerRad, model.sigmaThetaPerM,
                    model.sigmaXyMin, model.sigmaThetaMin, sigmaXy, sigmaTheta);
    const double eTheta = e.eTheta - turnScaleError * e.turn - headingDrift * e.forward;
    sum += (e.ex * e.ex + e.ey * e.ey) / (sigmaXy * sigmaXy) +
           eTheta * eTheta / (sigmaTheta * sigmaTheta);
  }
  return sum / static_cast<double>(errors.size());
}

/// log of a prior sigma, kept finite for a zero prior.
double logOf(double sigma) { return std::log(std::max(sigma, 1e-9)); }

}  // namespace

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
  double parameters[kParameters] = {logOf(prior.sigmaXyPerM),  logOf(prior.sigmaThetaPerRad),
                                    logOf(prior.sigmaThetaPerM), logOf(prior.sigmaXyMin),
                                    logOf(prior.sigmaThetaMin), initial.x(),
                                    initial.y()};
  auto* function = new ceres::AutoDiffFirstOrderFunction<NegativeLogLikelihood, kParameters>(
      new NegativeLogLikelihood{&errors});
  // Without enough turning the turn terms stay as given (the prior's sigma, no scale error).
  ceres::GradientProblem problem =
      out.turnsEstimated
          ? ceres::GradientProblem(function)
          : ceres::GradientProblem(function,
                                   new ceres::SubsetManifold(
                                       kParameters, std::vector<int>{kLogThetaPerRad, kTurnScale}));
  ceres::GradientProblemSolver::Options options;
  // The negative log-likelihood is a sum over every increment (-1e5 and below on a long log):
  // Ceres' default relative tolerances stop far from the optimum.
  options.max_num_iterations = 5000;
  options.function_tolerance = 1e-14;
  options.gradient_tolerance = 1e-14;
  options.parameter_tolerance = 1e-12;
  options.logging_type = ceres::SILENT;
  ceres::GradientProblemSolver::Summary summary;
  ceres::Solve(options, problem, parameters, &summary);
  if (!summary.IsSolutionUsable() || !std::isfinite(summary.final_cost))
    throw CalibrationError("the fit did not converge: " + summary.message);

  out.model = prior;
  out.model.sigmaXyPerM = std::exp(parameters[kLogXyPerM]);
  out.model.sigmaThetaPerRad = std::exp(parameters[kLogThetaPerRad]);
  out.model.sigmaThetaPerM = std::exp(parameters[kLogThetaPerM]);
  out.model.sigmaXyMin = std::exp(parameters[kLogXyMin]);
  out.model.sigmaThetaMin = std::exp(parameters[kLogThetaMin]);
  out.turnScaleError = parameters[kTurnScale];
  out.headingDrift = parameters[kHeadingDrift];
  out.normalisedErrorPrior = meanNormalisedError(errors, prior, 0.0, 0.0);
  out.normalisedErrorFitted =
      meanNormalisedError(errors, out.model, out.turnScaleError, out.headingDrift);
  return out;
}

}  // namespace sonarslam::smooth
