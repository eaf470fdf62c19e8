#pragma once
/// The options of the Ceres smoother (INI section `[smoother]`).

#include <sonarslam/core/enum_names.h>

#include <mrpt/config/CLoadableOptions.h>

#include <string>

namespace sonarslam::smooth
{
/// The robust loss on the observation factors (`[smoother] loss`).
enum class RobustLoss
{
  None,
  Huber,
  Cauchy
};

/// `[smoother] loss`.
inline constexpr EnumNames<RobustLoss, 3> kRobustLossNames{
    {{"none", RobustLoss::None}, {"huber", RobustLoss::Huber}, {"cauchy", RobustLoss::Cauchy}}};

/// Ceres's linear solvers the smoother offers (`[smoother] linear_solver`; the words are
/// Ceres's own, lower case). The dense ones factor a matrix of (3 x poses)^2 entries: only for
/// short runs.
enum class LinearSolver
{
  SparseNormalCholesky,
  SparseSchur,
  DenseSchur,
  DenseQr,
  IterativeSchur
};

/// `[smoother] linear_solver`.
inline constexpr EnumNames<LinearSolver, 5> kLinearSolverNames{
    {{"sparse_normal_cholesky", LinearSolver::SparseNormalCholesky},
     {"sparse_schur", LinearSolver::SparseSchur},
     {"dense_schur", LinearSolver::DenseSchur},
     {"dense_qr", LinearSolver::DenseQr},
     {"iterative_schur", LinearSolver::IterativeSchur}}};

/// How the smoother builds and solves its least-squares problem. Defaults equal the
/// `[smoother]` block of config/default.ini; loading rejects unknown keys and values out of
/// range (sonarslam::ConfigError).
struct SmootherOptions : public mrpt::config::CLoadableOptions
{
  /// Robust loss on the whitened observation residuals. The odometry factors are never
  /// robustified: odometry has no association errors.
  RobustLoss loss = RobustLoss::Huber;
  /// Where the loss leaves the quadratic, in whitened units (standard deviations).
  double lossScale = 2.0;
  int maxIterations = 100;
  double functionTolerance = 1e-8;
  double gradientTolerance = 1e-10;
  double parameterTolerance = 1e-8;
  LinearSolver linearSolver = LinearSolver::SparseNormalCholesky;
  int threads = 1;
  /// Also recover the 2x2 covariance of every landmark (the final pose's is always recovered).
  bool landmarkCovariance = true;
  /// radius_prior_std_m: every point landmark is a cylinder whose radius (lower bound 0) is
  /// estimated with its centre, under a zero-mean prior of this standard deviation (weak: a
  /// radius seen from one side only stays near 0, where it is confounded with the centre);
  /// 0 holds each radius at the map's value (the EKF's, 0 with [slam] point_model = point).
  double radiusPriorStdM = 0.1;
  /// A cylinder's point feature is the surface point facing this far behind the robot: the
  /// filter's model, one value for both estimators. Not a [smoother] key: loadSmoothFolderOptions
  /// sets it from [slam] cylinder_view_lag_m.
  double cylinderViewLagM = 0.15;
  /// The prior standard deviation of the range scale error k the readings' factors share: the
  /// filter's, one value for both estimators. Not a [smoother] key: loadSmoothFolderOptions sets
  /// it from [slam] initial_sigma_range_scale.
  double rangeScalePriorStd = 0.005;
  /// estimate_odometry_bias: also estimate the odometry's turn scale error s and heading drift
  /// c per metre, the filter's vehicle states (detail::BiasedOdometryResidual), under the
  /// filter's priors below (a prior sigma of 1e-6 or less holds its term at 0, as the filter
  /// does): the optimum over the filter's own model. Off, the odometry factors take the
  /// increments as read (config/pioneer_p3dx.ini: measured worse there with the EKF's
  /// associations). `sonarslam calibrate --reference smoother` always turns it on: the
  /// systematic errors must not stay in the residuals it fits the noise to.
  bool estimateOdometryBias = true;
  /// Not [smoother] keys: loadSmoothFolderOptions sets them from [slam]
  /// initial_sigma_turn_scale and initial_sigma_heading_drift.
  double turnScalePriorStd = 0.01;
  /// [slam] initial_turn_scale: the turn scale prior's mean (and the solve's first value).
  double turnScalePriorMean = 0.0;
  double headingDriftPriorStd = 1e-9;
  /// Not [smoother] keys: [slam] right_angle_sigma_deg, right_angle_tolerance_deg and
  /// right_angle_min_length_m, the filter's prior that walls meet at right angles. The smoother
  /// applies it to the map it starts from: each wall whose seen extent reaches the length and
  /// whose direction lies within the tolerance of square to the first such wall gets a factor
  /// tying the two at that multiple of 90 degrees (0 = off).
  double rightAngleSigmaDeg = 0.0;
  double rightAngleToleranceDeg = 3.0;
  double rightAngleMinLengthM = 2.0;
  /// causal_every_steps: also solve the problem of the measurements up to every this many
  /// steps (and up to the last), and report the pose each prefix gives its last step: the
  /// causal optimum (smoothCausally), the best estimate a filter with the same measurements and
  /// associations could give at that step. 0 = off (the default): it costs one solve per sample.
  int causalEverySteps = 0;
  /// Not a [smoother] key: false skips the covariance recovery (the final pose's and the
  /// landmarks'); smoothCausally's prefix solves need only the poses.
  bool recoverCovariances = true;

  void loadFromConfigFile(const mrpt::config::CConfigFileBase& source,
                          const std::string& section) override;
  void saveToConfigFile(mrpt::config::CConfigFileBase& target,
                        const std::string& section) const override;
};

}  // namespace sonarslam::smooth
