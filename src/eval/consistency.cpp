#include <sonarslam/core/angle.h>
#include <sonarslam/eval/consistency.h>

#include <Eigen/Cholesky>
#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/normal.hpp>
#include <cmath>
#include <stdexcept>
#include <string>

namespace sonarslam::eval
{
double poseNees(const Pose2& estimate, const Eigen::Matrix3d& covariance, const Pose2& truth)
{
  const Eigen::Vector3d e(estimate.x - truth.x, estimate.y - truth.y,
                          angleDifference(estimate.phi, truth.phi));
  const Eigen::LLT<Eigen::Matrix3d> factor(covariance);
  if (!covariance.allFinite() || (covariance - covariance.transpose()).cwiseAbs().maxCoeff() >
                                     1e-9 * covariance.cwiseAbs().maxCoeff() ||
      factor.info() != Eigen::Success)
    throw std::invalid_argument("NEES: the pose covariance is not symmetric positive definite");
  return e.dot(factor.solve(e));
}

double meanPoseNees(const std::vector<Pose2>& estimate, const std::vector<Eigen::Matrix3d>& covariance,
                    const std::vector<Pose2>& truth)
{
  if (estimate.empty() || estimate.size() != covariance.size() || estimate.size() != truth.size())
    throw std::invalid_argument("NEES: " + std::to_string(estimate.size()) + " poses, " +
                                std::to_string(covariance.size()) + " covariances and " +
                                std::to_string(truth.size()) + " true poses (need as many, at least one)");
  double sum = 0;
  for (std::size_t k = 0; k < estimate.size(); ++k) sum += poseNees(estimate[k], covariance[k], truth[k]);
  return sum / double(estimate.size());
}

std::pair<double, double> meanChiSquareBounds95(std::size_t samples, int dof)
{
  if (samples == 0 || dof < 1) throw std::invalid_argument("chi-square bounds: need samples and dof >= 1");
  const boost::math::chi_squared_distribution<double> chi2(double(samples) * dof);
  const double n = double(samples);
  return {boost::math::quantile(chi2, 0.025) / n, boost::math::quantile(chi2, 0.975) / n};
}

NeesSummary summariseNees(const std::vector<double>& nees, int dof)
{
  if (nees.empty()) throw std::invalid_argument("NEES summary: no samples");
  NeesSummary s;
  s.samples = nees.size();
  for (double v : nees) s.mean += v / double(nees.size());
  std::tie(s.lowerBound, s.upperBound) = meanChiSquareBounds95(nees.size(), dof);
  std::tie(s.stepLowerBound, s.stepUpperBound) = meanChiSquareBounds95(1, dof);
  std::size_t inside = 0;
  for (double v : nees) inside += (v >= s.stepLowerBound && v <= s.stepUpperBound);
  s.fractionInsideStepBounds = double(inside) / double(nees.size());
  return s;
}

double truncatedNormalRms(double probability)
{
  if (!(probability > 0 && probability < 1))
    throw std::invalid_argument("truncated normal: the probability must lie in (0, 1)");
  const boost::math::normal_distribution<double> normal;
  const double c = boost::math::quantile(normal, 0.5 + 0.5 * probability);
  return std::sqrt(1.0 - 2.0 * c * boost::math::pdf(normal, c) / probability);
}

double fractionWithinBounds(const std::vector<Eigen::Vector2d>& innovations,
                            const std::vector<Eigen::Vector2d>& bounds)
{
  if (innovations.size() != bounds.size())
    throw std::invalid_argument("innovation fraction: innovations and bounds differ in number");
  if (innovations.empty()) return 0.0;
  std::size_t inside = 0;
  for (std::size_t i = 0; i < innovations.size(); ++i)
    for (int k = 0; k < 2; ++k) inside += std::abs(innovations[i][k]) <= bounds[i][k];
  return double(inside) / double(2 * innovations.size());
}

}  // namespace sonarslam::eval
