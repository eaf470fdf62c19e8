#pragma once
/// Calibration on a log without ground truth (a real robot's): the odometry's and the sonar's
/// noise from the smoother's residuals, corrected for what the fit absorbs (variance component
/// estimation: each residual's expected square is its variance times its redundancy number).

#include <sonarslam/results/landmark.h>
#include <sonarslam/results/records.h>
#include <sonarslam/smooth/odometry_calibration.h>
#include <sonarslam/smooth/smoother.h>

#include <cstddef>
#include <functional>
#include <optional>
#include <vector>

namespace sonarslam::smooth
{
/// A sonar reading's noise as the filter models it: a reading of range d has the standard
/// deviation sqrt(a^2 + (b d)^2 + e^2), with sqrt(a^2 + (b d)^2) the detectors' reading error
/// (rangeSigma of [line_detector] range_std_m, range_std_fraction) and e what the landmark's
/// model leaves out ([slam] wall_range_std_m for a wall, point_range_std_m for a point).
struct RangeNoiseModel
{
  double stdM = 0.002;          ///< a: range_std_m.
  double stdFraction = 0.005;   ///< b: range_std_fraction.
  double wallExtraM = 0;        ///< e of a wall: wall_range_std_m.
  double pointExtraM = 0;       ///< e of a point: point_range_std_m.

  /// The standard deviation of a reading of `range` of a landmark of `type`.
  double sigma(double range, results::LandmarkType type) const;
};

/// The least readings of a type (walls, points) calibrateRangeNoise fits its terms to.
inline constexpr std::size_t kLeastReadingsToFit = 30;

/// What calibrateRangeNoise found.
struct RangeCalibration
{
  /// The fitted model: a and b from the wall readings (kept without them; a at least 1e-4,
  /// the least range_std_m), the point term from the point readings (kept without them), the
  /// wall term the prior's.
  RangeNoiseModel model;
  std::size_t wallReadings = 0, pointReadings = 0;  ///< Used in the fit (0: that term kept).
  /// With a residual, before outliers: fewer than kLeastReadingsToFit of a type left after them
  /// keep its terms the prior's.
  std::size_t wallReadingsSeen = 0, pointReadingsSeen = 0;
  /// Left out: more than 4 fitted sigmas off (an echo of something else than the landmark it
  /// updated: the smoother's robust loss bounds their weight, not their residual).
  std::size_t outliers = 0;
  /// The sum of e^2 / sigma^2 over the readings used, over the sum of their redundancies 1 - h:
  /// 1 when the model fits. calibrateFromSmoother: the prior's on the first solve, the fit's
  /// on the last.
  double normalisedErrorPrior = 0, normalisedErrorFitted = 0;
};

/// Maximum-likelihood fit of RangeNoiseModel to the smoother's reading residuals
/// (`residuals[i].row` indexes `readings`), each of expected square sigma^2 (1 - h): the
/// estimating equations of calibrateOdometryNoiseFromResiduals. A type with fewer than
/// kLeastReadingsToFit readings keeps the prior's terms (a short log's odometry can still be
/// calibrated).
RangeCalibration calibrateRangeNoise(const std::vector<results::ReadingUpdate>& readings,
                                     const std::vector<ReadingResidual>& residuals,
                                     const RangeNoiseModel& prior);

/// What calibrateFromSmoother found.
struct SmootherCalibration
{
  OdometryCalibration odometry;
  std::optional<RangeCalibration> range;  ///< When the run has raw readings.
  int rounds = 0;                         ///< Solves done.
  /// The largest relative change of a fitted sigma in the last round (below 1 %: converged).
  double lastChange = 0;
  bool converged = false;
};

/// Iterates smoothRun, with the odometry's turn scale error and heading drift estimated
/// (SmootherOptions::estimateOdometryBias; OdometryCalibration's are the solve's plus what the
/// residuals still hold), with the current models (the readings' sigmas set from `rangePrior`,
/// then from each fit; the odometry from `input.odometryNoise`), fits both models to the
/// residuals (calibrateOdometryNoiseFromResiduals, calibrateRangeNoise), and solves again with
/// the fits, until no sigma moves by more than 1 % or after `maxRounds` solves: the weights a
/// variance component estimate converges to. Throws CalibrationError (too little data) or
/// std::runtime_error (the smoother's covariance cannot be recovered).
/// `onRound` (when set) sees the result after every solve (progress).
SmootherCalibration calibrateFromSmoother(
    SmootherInput input, SmootherOptions options, const RangeNoiseModel& rangePrior, int maxRounds = 8,
    const std::function<void(const SmootherCalibration&)>& onRound = {});

}  // namespace sonarslam::smooth
