#include <sonarslam/smooth/residual_calibration.h>
#include <sonarslam/core/range_noise.h>

#include "likelihood_fit.h"

#include <ceres/autodiff_first_order_function.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace sonarslam::smooth
{
namespace
{
/// The least [line_detector] range_std_m (its loader's bound): a fit below it says "none".
constexpr double kLeastStdM = 1e-4;
/// A reading this many fitted sigmas off is an outlier (two-sided 6e-5 for a Gaussian).
constexpr double kOutlierSigmas = 4.0;

/// One reading in the fit.
struct RangeError
{
  double range = 0;
  bool wall = true;
  double error = 0;       ///< Predicted minus measured, metres.
  double redundancy = 1;  ///< 1 - h.
};

enum Parameter
{
  kLogStd,
  kLogFraction,
  kLogPointExtra,
  kParameters
};

/// The model's variance of a reading (RangeNoiseModel), for doubles and Ceres Jets alike.
template <typename T>
T variance(const RangeError& e, const T& a, const T& b, const T& wallExtra, const T& pointExtra)
{
  const T base = rangeSigma(a, b, T(e.range));
  const T extra = e.wall ? wallExtra : pointExtra;
  return base * base + extra * extra;
}

struct NegativeLogLikelihood
{
  const std::vector<RangeError>* errors;
  double wallExtra;

  template <typename T>
  bool operator()(const T* const p, T* cost) const
  {
    using std::exp;
    using std::log;
    const T a = exp(p[kLogStd]), b = exp(p[kLogFraction]), pointExtra = exp(p[kLogPointExtra]);
    T sum(0.0);
    for (const auto& e : *errors)
    {
      const T v = variance(e, a, b, T(wallExtra), pointExtra);
      // r log sigma + e^2 / (2 sigma^2): see odometry_calibration.cpp.
      sum += T(0.5 * e.redundancy) * log(v) + T(e.error * e.error) / (T(2.0) * v);
    }
    cost[0] = sum;
    return true;
  }
};

double meanNormalisedError(const std::vector<RangeError>& errors, const RangeNoiseModel& model)
{
  double sum = 0, redundancy = 0;
  for (const auto& e : errors)
  {
    sum += e.error * e.error /
           variance(e, model.stdM, model.stdFraction, model.wallExtraM, model.pointExtraM);
    redundancy += e.redundancy;
  }
  return redundancy > 0 ? sum / redundancy : 0.0;
}

double logOf(double sigma) { return std::log(std::max(sigma, 1e-6)); }

/// The maximum-likelihood model of `errors`, started from `start`.
RangeNoiseModel fitModel(const std::vector<RangeError>& errors, const RangeNoiseModel& start,
                         bool fitBase, bool fitPoints)
{
  double parameters[kParameters] = {logOf(start.stdM), logOf(start.stdFraction),
                                    logOf(start.pointExtraM)};
  auto* function = new ceres::AutoDiffFirstOrderFunction<NegativeLogLikelihood, kParameters>(
      new NegativeLogLikelihood{&errors, start.wallExtraM});
  std::vector<int> held;
  if (!fitBase)
  {
    held.push_back(kLogStd);
    held.push_back(kLogFraction);
  }
  if (!fitPoints) held.push_back(kLogPointExtra);
  detail::minimiseNegativeLogLikelihood(function, parameters, kParameters, held, "range noise");
  RangeNoiseModel model = start;
  if (fitBase)
  {
    model.stdM = std::exp(parameters[kLogStd]);
    model.stdFraction = std::exp(parameters[kLogFraction]);
  }
  if (fitPoints) model.pointExtraM = std::exp(parameters[kLogPointExtra]);
  // The least range_std_m the detectors take ([line_detector], [motion_lines]).
  model.stdM = std::max(model.stdM, kLeastStdM);
  return model;
}

/// The largest relative difference between the sigmas of two models.
double relativeChange(const slam::OdometryNoiseModel& a, const slam::OdometryNoiseModel& b)
{
  const auto x = a.sigmas(), y = b.sigmas();
  double largest = 0;
  for (std::size_t k = 0; k < x.size(); ++k)
    largest = std::max(largest, std::abs(x[k] - y[k]) / std::max(std::abs(y[k]), 1e-12));
  return largest;
}

double relativeChange(const RangeNoiseModel& a, const RangeNoiseModel& b)
{
  // A term below 0.1 mm (a fraction below 1e-4) is "none" either way.
  const auto change = [](double x, double y, double floor) {
    return std::abs(x - y) / std::max(std::abs(y), floor);
  };
  return std::max({change(a.stdM, b.stdM, 1e-4), change(a.stdFraction, b.stdFraction, 1e-4),
                   change(a.pointExtraM, b.pointExtraM, 1e-4)});
}

}  // namespace

double RangeNoiseModel::sigma(double range, results::LandmarkType type) const
{
  RangeError reading;
  reading.range = range;
  reading.wall = type == results::LandmarkType::Line;
  return std::sqrt(variance(reading, stdM, stdFraction, wallExtraM, pointExtraM));
}

RangeCalibration calibrateRangeNoise(const std::vector<results::ReadingUpdate>& readings,
                                     const std::vector<ReadingResidual>& residuals,
                                     const RangeNoiseModel& prior)
{
  std::vector<RangeError> all;
  for (const ReadingResidual& r : residuals)
  {
    if (r.row >= readings.size())
      throw CalibrationError("a residual of reading " + std::to_string(r.row) + " of " +
                             std::to_string(readings.size()));
    if (!(std::isfinite(r.error) && std::isfinite(r.redundancy)))
      throw CalibrationError("reading " + std::to_string(r.row) + ": its residual is not finite");
    const results::ReadingUpdate& reading = readings[r.row];
    all.push_back({reading.range, reading.type == results::LandmarkType::Line, r.error, r.redundancy});
  }
  RangeCalibration out;
  out.model = prior;
  out.wallReadingsSeen = std::count_if(all.begin(), all.end(), [](const RangeError& e) { return e.wall; });
  out.pointReadingsSeen = all.size() - out.wallReadingsSeen;
  // Outliers by the current model; refit on the rest until the set no longer changes.
  std::vector<RangeError> used = all;
  for (int round = 0; round < 10; ++round)
  {
    const std::size_t walls = std::count_if(used.begin(), used.end(), [](const RangeError& e) { return e.wall; });
    const std::size_t points = used.size() - walls;
    if (walls < kLeastReadingsToFit && points < kLeastReadingsToFit)
    {
      // Too few of either (from the start, or once the outliers are out): the prior's terms.
      out.model = prior, out.wallReadings = out.pointReadings = 0;
      break;
    }
    // a and b from walls only: the point term would take what they leave.
    const bool fitWalls = walls >= kLeastReadingsToFit, fitPoints = points >= kLeastReadingsToFit;
    // A term not fitted this round is the prior's (an earlier round's fit of it would
    // otherwise stand, reported as kept).
    RangeNoiseModel start = out.model;
    if (!fitWalls) start.stdM = prior.stdM, start.stdFraction = prior.stdFraction;
    if (!fitPoints) start.pointExtraM = prior.pointExtraM;
    out.model = fitModel(used, start, fitWalls, fitPoints);
    out.wallReadings = fitWalls ? walls : 0;
    out.pointReadings = fitPoints ? points : 0;
    std::vector<RangeError> kept;
    for (const RangeError& e : all)
    {
      const double v = variance(e, out.model.stdM, out.model.stdFraction, out.model.wallExtraM,
                                out.model.pointExtraM);
      if (e.error * e.error <= kOutlierSigmas * kOutlierSigmas * v * e.redundancy) kept.push_back(e);
    }
    const bool same = kept.size() == used.size();
    used = std::move(kept);
    if (same) break;
  }
  out.outliers = all.size() - used.size();
  out.normalisedErrorPrior = meanNormalisedError(used, prior);
  out.normalisedErrorFitted = meanNormalisedError(used, out.model);
  return out;
}

SmootherCalibration calibrateFromSmoother(SmootherInput input, SmootherOptions options,
                                          const RangeNoiseModel& rangePrior, int maxRounds,
                                          const std::function<void(const SmootherCalibration&)>& onRound)
{
  // The odometry's systematic errors in the solve, not in the residuals the noise is fitted to.
  options.estimateOdometryBias = true;
  SmootherCalibration out;
  SmootherResult solved;
  RangeNoiseModel range = rangePrior;
  slam::OdometryNoiseModel odometry = input.odometryNoise;
  double odometryPriorError = 0, rangePriorError = 0;
  for (out.rounds = 1; out.rounds <= maxRounds; ++out.rounds)
  {
    input.odometryNoise = odometry;
    for (auto& reading : input.readings) reading.sigma = range.sigma(reading.range, reading.type);
    SmootherResiduals residuals;
    solved = smoothRun(input, options, &residuals);
    out.odometry = calibrateOdometryNoiseFromResiduals(input.odometry, residuals.increments, odometry);
    if (out.rounds == 1) odometryPriorError = out.odometry.normalisedErrorPrior;
    out.lastChange = relativeChange(out.odometry.model, odometry);
    if (!input.readings.empty())
    {
      out.range = calibrateRangeNoise(input.readings, residuals.readings, range);
      if (out.rounds == 1) rangePriorError = out.range->normalisedErrorPrior;
      out.lastChange = std::max(out.lastChange, relativeChange(out.range->model, range));
      range = out.range->model;
    }
    odometry = out.odometry.model;
    if (onRound) onRound(out);
    if (out.lastChange < 0.01)
    {
      out.converged = true;
      break;
    }
  }
  out.rounds = std::min(out.rounds, maxRounds);
  // What the smoother estimated, plus what the residuals still hold of it.
  out.odometry.turnScaleError += solved.turnScaleError.value_or(0.0);
  out.odometry.headingDrift += solved.headingDrift.value_or(0.0);
  // The prior's figure is that of the first solve (the prior's weights), the fit's that of the
  // last.
  out.odometry.normalisedErrorPrior = odometryPriorError;
  if (out.range) out.range->normalisedErrorPrior = rangePriorError;
  return out;
}

}  // namespace sonarslam::smooth
