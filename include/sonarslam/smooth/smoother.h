#pragma once
/// The offline optimum: a batch least-squares smoother over every pose and landmark of a run.

#include <sonarslam/core/pose.h>
#include <sonarslam/results/records.h>
#include <sonarslam/results/slam_csv.h>
#include <sonarslam/results/landmark.h>
#include <sonarslam/smooth/line_geometry.h>
#include <sonarslam/smooth/smoother_options.h>
#include <sonarslam/slam/odometry_noise.h>

#include <Eigen/Core>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace sonarslam::smooth
{
/// Everything the smoother needs: the odometry and the initial pose of every step, the initial
/// landmarks, and the observations with their associations.
struct SmootherInput
{
  std::vector<Pose2> odometry;      ///< Odometry pose of each step (increments become factors).
  std::vector<Pose2> initialPoses;  ///< Initial estimate of each step's pose (the EKF's).
  std::vector<results::Landmark> landmarks;  ///< Initial landmark estimates (the EKF's map).
  std::vector<results::Association> associations;  ///< Association::step indexes the two vectors above.
  /// The raw readings the EKF updated landmarks with (readings.csv), each a range factor on the
  /// same model (models::observeWallRange, models::observeRange) with the run's range scale
  /// error k; ReadingUpdate::step indexes the poses too.
  std::vector<results::ReadingUpdate> readings;
  /// The EKF's odometry noise model (the slam stage's `[odometry_noise]`), so that both
  /// estimators weigh the odometry alike.
  slam::OdometryNoiseModel odometryNoise;
};

/// How the solve went, in Ceres's terms (cost = half the sum of squared whitened residuals).
struct SolveSummary
{
  double initialCost = 0;
  double finalCost = 0;
  int iterations = 0;
  double seconds = 0;  ///< Wall time of building, solving and recovering covariances.
  double covarianceSeconds = 0;  ///< The part of `seconds` spent recovering covariances.
  bool converged = false;
  std::string report;  ///< Ceres's one-line summary.
};

/// The smoothed trajectory and map.
struct SmootherResult
{
  std::vector<Pose2> poses;         ///< One per step.
  std::vector<results::Landmark> landmarks;  ///< Same order and ids as the input; params normalised,
                                    ///< covariance recovered, line extents projected anew.
  SolveSummary summary;
  /// Covariance of the final pose (x, y, theta) relative to the first one (the fixed gauge).
  std::optional<Eigen::Matrix3d> finalPoseCovariance;
  std::size_t odometryFactors = 0, pointFactors = 0, lineFactors = 0;
  std::size_t readingFactors = 0;  ///< Range factors of raw readings (walls and points).
  std::size_t rightAngleFactors = 0;  ///< Walls tied at right angles (rightAngleSigmaDeg).
  /// The range scale error k the readings measure (a reading of geometric range d reads
  /// d (1 + k)), when there are readings, and its standard deviation when the covariances
  /// were recovered.
  std::optional<double> rangeScaleError, rangeScaleErrorSigma;
  /// The odometry's turn scale error s and heading drift c per metre
  /// (detail::BiasedOdometryResidual), with SmootherOptions::estimateOdometryBias.
  std::optional<double> turnScaleError, headingDrift;
  std::size_t unobservedLandmarks = 0;  ///< Landmarks without observations, left unchanged.
};

/// What the solution leaves of one odometry increment (the factor between the poses of steps
/// `step` - 1 and `step`): the smoothed increment minus the measured one, in the frame of the
/// earlier pose (angle wrapped), and per component its redundancy number 1 - h, with h the
/// diagonal entry of the whitened problem's hat matrix J (J'J)^-1 J' (the share of that
/// component's error the fit absorbs into the estimate). A component of variance sigma^2 leaves a
/// residual of expected square sigma^2 (1 - h): the correction a noise estimate from the
/// residuals of a log without ground truth needs (variance component estimation).
struct IncrementResidual
{
  std::size_t step = 0;
  Eigen::Vector3d error = Eigen::Vector3d::Zero();
  Eigen::Vector3d redundancy = Eigen::Vector3d::Ones();
};

/// What the solution leaves of one raw reading (`SmootherInput::readings[row]`): the predicted
/// range (k applied) minus the measured one, metres, and its redundancy number (as above).
struct ReadingResidual
{
  std::size_t row = 0;
  double error = 0;
  double redundancy = 1;
};

/// The residuals of every odometry factor and every reading factor of a solve.
struct SmootherResiduals
{
  std::vector<IncrementResidual> increments;  ///< One per step after the first.
  std::vector<ReadingResidual> readings;      ///< One per row of SmootherInput::readings.
};

/// The measurements the EKF used, so that the smoother does not count a reading twice: a
/// landmark the EKF updated with raw readings (any row of `input.readings`) keeps only the
/// associations that initialised it (Association::initialised; the EKF's update with features
/// was skipped for it, and its line or point features share readings with each other and with
/// the raw ones), and a point landmark also its features after its last reading (a cylinder
/// thicker than [slam] point_readings_max_radius_m is updated with its features from then on:
/// without them the column scene's smoother fitted its radius to the first pass's readings,
/// 0.139 m for 0.2); every other landmark keeps its features. Returns how many associations
/// were dropped.
std::size_t useReadingsInPlaceOfFeatures(SmootherInput& input);

/// Builds and solves the problem: odometry factors between consecutive poses, a point or line
/// factor per association, a range factor per reading (with one range scale error k for the run
/// under the prior N(0, rangeScalePriorStd^2)), all whitened by the square root of their information; poses and
/// lines have their angles on a wrapping manifold; the first pose is held fixed (the gauge).
/// Throws std::invalid_argument for inconsistent input (sizes, unknown landmark ids, type
/// mismatches, step indices out of range, covariances not positive definite).
/// With `residuals`, also fills it at the solution (the redundancies from the covariance of the
/// blocks each factor touches, radii held at their values; costs a covariance recovery over
/// every pose). Throws std::runtime_error when the redundancies cannot be computed
/// (rank-deficient Jacobian).
SmootherResult smoothRun(const SmootherInput& input, const SmootherOptions& options,
                         SmootherResiduals* residuals = nullptr);

/// The problem of the measurements up to step `lastStep` alone: the odometry and initial poses
/// of steps 0..lastStep, the associations and readings of those steps, every landmark (one not
/// observed by then stays out of the solve, SmootherResult::unobservedLandmarks), each wall's
/// extent the span of its readings' feet up to `lastStep` (none without readings). Throws
/// std::invalid_argument when `lastStep` is not a step of `input`.
SmootherInput prefixOf(const SmootherInput& input, std::size_t lastStep);

/// The causal optimum of a run: at each sampled step k, the last pose of the smoother's solution
/// of prefixOf(input, k). That is the best estimate of the pose at k that a filter with the same
/// measurements and associations could give, as a filter has nothing of what comes after k and
/// the smoother over the whole run has it all. So the EKF's distance from the smoother splits
/// into the filter's own part (the EKF against this) and causality's (this against the
/// smoother). The prefixes still share with the whole run the landmarks' starting values (the
/// EKF's final map); a prefix's walls are seen as far as their readings up to its last step
/// reach (prefixOf), so the right-angle factors tie only walls seen long enough by then.
struct CausalOptimum
{
  std::size_t everySteps = 0;
  std::vector<std::size_t> steps;  ///< everySteps, 2 everySteps, ... and the run's last step.
  std::vector<Pose2> poses;        ///< The prefix solution's last pose, one per entry of steps.
  std::size_t converged = 0;       ///< Prefix solves Ceres reported converged.
  double seconds = 0;              ///< Wall time of all the solves.
};

/// Solves prefixOf(input, k) for each sampled step (`options` without the covariance recovery)
/// and keeps each solution's last pose. `progress`, when given, is called after each solve with
/// the number done and the number in all. Throws std::invalid_argument for `everySteps` 0 or
/// inconsistent input (as smoothRun).
CausalOptimum smoothCausally(const SmootherInput& input, const SmootherOptions& options,
                             std::size_t everySteps,
                             const std::function<void(std::size_t, std::size_t)>& progress = {});

}  // namespace sonarslam::smooth
