#include <sonarslam/slam/divergence_guard.h>

#include <Eigen/Dense>
#include <cmath>
#include <sstream>

namespace sonarslam::slam
{
namespace
{
[[noreturn]] void diverged(std::size_t step, double time, const std::string& problem)
{
  std::ostringstream msg;
  msg.precision(15);
  msg << "EKF diverged at step " << step << " (time " << time << " s): " << problem
      << ". The run is stopped; check the odometry and the feature covariances of this step.";
  throw DivergenceError(msg.str());
}

bool definite(const Eigen::Matrix2d& block)
{
  return block(0, 0) > 0 && block.determinant() > 0;
}
}  // namespace

void checkFilterHealth(const Eigen::Ref<const Eigen::VectorXd>& state, StateCovarianceRef P,
                       std::size_t step, double time, double symmetryTolerance, HealthCheck depth,
                       Eigen::Index vehicleSize)
{
  const Eigen::Index n = state.size();
  if (P.rows() != n || P.cols() != n)
    diverged(step, time, "the covariance does not match the state size");
  for (Eigen::Index i = 0; i < n; ++i)
    if (!std::isfinite(state[i]))
      diverged(step, time, "state entry " + std::to_string(i) + " is not finite");
  double largestDiagonal = 0;
  for (Eigen::Index i = 0; i < n; ++i)
  {
    if (!std::isfinite(P(i, i)) || P(i, i) <= 0)
      diverged(step, time, "covariance diagonal entry " + std::to_string(i) + " is not a positive number");
    largestDiagonal = std::max(largestDiagonal, P(i, i));
  }
  const Eigen::Matrix3d robot = P.block<3, 3>(0, 0);
  Eigen::LLT<Eigen::Matrix3d> robotFactor(0.5 * (robot + robot.transpose()));
  if (robotFactor.info() != Eigen::Success)
    diverged(step, time, "the robot pose covariance is not positive definite");
  for (Eigen::Index i = vehicleSize; i + 1 < n; i += 2)
    if (!definite(P.block<2, 2>(i, i)))
      diverged(step, time, "the covariance of landmark " + std::to_string((i - vehicleSize) / 2) +
                               " is not positive definite");
  if (depth == HealthCheck::Quick) return;

  if (!P.allFinite()) diverged(step, time, "the covariance has non-finite entries");
  const double asymmetry = (P - P.transpose()).cwiseAbs().maxCoeff();
  if (asymmetry > symmetryTolerance * largestDiagonal)
  {
    std::ostringstream msg;
    msg << "the covariance is not symmetric (largest |P - P^T| = " << asymmetry << ")";
    diverged(step, time, msg.str());
  }
  const Eigen::LDLT<Eigen::MatrixXd> factor(0.5 * (P + P.transpose()));
  // Pivots below zero by more than round-off: a long SLAM run's covariance is nearly singular
  // (landmarks seen from one pose are almost fully correlated), so exact zero is not the test.
  if (factor.info() != Eigen::Success || factor.vectorD().minCoeff() < -1e-9 * largestDiagonal)
    diverged(step, time, "the covariance is not positive definite");
}

}  // namespace sonarslam::slam
