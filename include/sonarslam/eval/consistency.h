#pragma once
/// Filter consistency against ground truth: NEES of the robot pose with chi-square bounds, and
/// the fraction of innovations inside their 2-sigma bounds.

#include <sonarslam/core/pose.h>

#include <Eigen/Core>
#include <vector>

namespace sonarslam::eval
{
/// Normalised estimation error squared of one pose: e^T P^-1 e with e = (dx, dy, wrapped
/// dtheta). Throws std::invalid_argument when P is not symmetric positive definite.
double poseNees(const Pose2& estimate, const Eigen::Matrix3d& covariance, const Pose2& truth);

/// The mean of poseNees over a trajectory, each pose with its own covariance: the EKF's NEES
/// with its covariance, or another estimate's error measured in the EKF's covariance (the
/// offline optimum's: a consistent EKF gives it at most 3 on average, since the optimum knows
/// more). Throws std::invalid_argument when the lists differ in length or are empty, or for a
/// covariance poseNees rejects.
double meanPoseNees(const std::vector<Pose2>& estimate, const std::vector<Eigen::Matrix3d>& covariance,
                    const std::vector<Pose2>& truth);

/// The mean NEES of a run and the two-sided 95% interval a consistent filter's mean falls in.
///
/// For N independent 3-dof NEES samples, N * mean is chi-square with 3N dof, so the interval
/// is [chi2inv(0.025, 3N) / N, chi2inv(0.975, 3N) / N]. Successive steps of one run are not
/// independent, so for one run this interval is narrower than it should be: read it as the
/// Monte-Carlo bound when `mean` averages one step over N runs, and as a rough guide otherwise.
/// `fractionInsideStepBounds` is the share of steps whose own NEES lies in the 3-dof 95%
/// interval [0.216, 9.348], which needs no independence (a consistent filter gives ~95%).
struct NeesSummary
{
  double mean = 0;
  double lowerBound = 0;
  double upperBound = 0;
  std::size_t samples = 0;
  double fractionInsideStepBounds = 0;
  double stepLowerBound = 0;
  double stepUpperBound = 0;
};

/// Summarises NEES values of 3-dof poses. Throws std::invalid_argument for an empty list.
NeesSummary summariseNees(const std::vector<double>& nees, int dof = 3);

/// The two-sided 95% interval of the mean of `samples` chi-square(dof) variables.
std::pair<double, double> meanChiSquareBounds95(std::size_t samples, int dof);

/// The root mean square of a standard normal variable conditioned on lying inside its
/// two-sided interval of `probability` (|z| < c, P = probability): sqrt(1 - 2 c phi(c) / P).
/// What a consistent filter's innovations over their sigma give when only those inside a gate
/// of that probability are kept (0.871 at 0.95, 0.962 at 0.99; 1 as the probability nears 1).
/// Throws std::invalid_argument outside (0, 1).
double truncatedNormalRms(double probability);

/// Fraction of innovation components with |nu_k| <= bound_k (bounds are 2 sigma).
/// Throws std::invalid_argument when the lists differ in length; 0 components give 0.
double fractionWithinBounds(const std::vector<Eigen::Vector2d>& innovations,
                            const std::vector<Eigen::Vector2d>& bounds);

}  // namespace sonarslam::eval
