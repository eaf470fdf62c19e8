#include <sonarslam/core/angle.h>
#include "detect/line_fit.h"

#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>

namespace sonarslam::detect
{
namespace
{
/// rho >= 0 by flipping the normal (which negates the rho-alpha covariance); alpha in
/// (-pi, pi].
void normalise(FittedLine& line)
{
  if (line.rho < 0)
  {
    line.rho = -line.rho;
    line.alpha += kPi;
    line.covariance(0, 1) = -line.covariance(0, 1);
    line.covariance(1, 0) = -line.covariance(1, 0);
  }
  line.alpha = wrapToPi(line.alpha);
}

/// Whether the covariance of a fit takes the residuals into account.
enum class ResidualScaling
{
  None,           ///< (J^T W J)^-1: the reading noise propagated through the fit.
  InflateIfLarge  ///< ... times the reduced chi-square when it exceeds one.
};

double weightedSquaredSum(const Eigen::VectorXd& residuals, const Eigen::VectorXd& sigmas)
{
  return (residuals.array() / sigmas.array()).square().sum();
}

/// The fit's covariance; empty when the information matrix is (nearly) singular.
std::optional<Eigen::Matrix2d> covarianceFromJacobian(const Eigen::MatrixX2d& jacobian,
                                                      const Eigen::VectorXd& residuals,
                                                      const Eigen::VectorXd& sigmas,
                                                      ResidualScaling scaling)
{
  const Eigen::VectorXd weights = sigmas.array().square().inverse();
  const Eigen::Matrix2d information = jacobian.transpose() * weights.asDiagonal() * jacobian;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen(information);
  if (!(eigen.eigenvalues()(0) > 1e-9 * eigen.eigenvalues()(1))) return std::nullopt;
  double scale = 1.0;
  const auto dof = residuals.size() - 2;
  if (scaling == ResidualScaling::InflateIfLarge && dof > 0)
    scale = std::max(1.0, weightedSquaredSum(residuals, sigmas) / double(dof));
  return Eigen::Matrix2d(scale * information.inverse());
}

void checkSizes(std::size_t a, std::size_t b, const char* what)
{
  if (a != b) throw std::invalid_argument(std::string(what) + ": input sizes differ");
}
}  // namespace

std::optional<FittedLine> fitLineThroughPoints(const std::vector<Point2>& points,
                                               const std::vector<double>& sigmas)
{
  checkSizes(points.size(), sigmas.size(), "fitLineThroughPoints");
  if (points.size() < 2) return std::nullopt;
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  double totalWeight = 0;
  for (std::size_t k = 0; k < points.size(); ++k)
  {
    const double w = 1.0 / (sigmas[k] * sigmas[k]);
    centroid += w * Eigen::Vector2d(points[k].x, points[k].y);
    totalWeight += w;
  }
  centroid /= totalWeight;
  Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
  for (std::size_t k = 0; k < points.size(); ++k)
  {
    const Eigen::Vector2d e = Eigen::Vector2d(points[k].x, points[k].y) - centroid;
    scatter += e * e.transpose() / (sigmas[k] * sigmas[k]);
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen(scatter);
  if (!(eigen.eigenvalues()(1) > 1e-12)) return std::nullopt;  // all points coincide
  const Eigen::Vector2d normal = eigen.eigenvectors().col(0);  // least spread direction
  FittedLine line;
  line.alpha = std::atan2(normal.y(), normal.x());
  line.rho = normal.dot(centroid);
  normalise(line);

  const double c = std::cos(line.alpha), s = std::sin(line.alpha);
  Eigen::MatrixX2d jacobian(points.size(), 2);
  Eigen::VectorXd residuals(points.size()), sigma(points.size());
  for (std::size_t k = 0; k < points.size(); ++k)
  {
    const auto& p = points[k];
    residuals(k) = p.x * c + p.y * s - line.rho;
    jacobian(k, 0) = -1.0;
    jacobian(k, 1) = -p.x * s + p.y * c;
    sigma(k) = sigmas[k];
  }
  const auto covariance =
      covarianceFromJacobian(jacobian, residuals, sigma, ResidualScaling::InflateIfLarge);
  if (!covariance) return std::nullopt;
  line.covariance = *covariance;
  line.residualChiSquare = weightedSquaredSum(residuals, sigma);
  line.residualDof = int(points.size()) - 2;
  return line;
}

std::optional<FittedLine> fitLineTangentToCircles(const std::vector<Point2>& centres,
                                                  const std::vector<double>& radii,
                                                  const std::vector<double>& sigmas,
                                                  double initialAlpha)
{
  checkSizes(centres.size(), radii.size(), "fitLineTangentToCircles");
  checkSizes(centres.size(), sigmas.size(), "fitLineTangentToCircles");
  const auto n = static_cast<Eigen::Index>(centres.size());
  if (n < 2) return std::nullopt;
  Eigen::VectorXd weights(n), sigma(n);
  for (Eigen::Index k = 0; k < n; ++k)
  {
    sigma(k) = sigmas[k];
    weights(k) = 1.0 / (sigmas[k] * sigmas[k]);
  }
  // Residual e_k = rho - c_k.x cos(alpha) - c_k.y sin(alpha) - r_k.
  auto evaluate = [&](double rho, double alpha, Eigen::VectorXd& e, Eigen::MatrixX2d& j) {
    const double c = std::cos(alpha), s = std::sin(alpha);
    for (Eigen::Index k = 0; k < n; ++k)
    {
      e(k) = rho - centres[k].x * c - centres[k].y * s - radii[k];
      j(k, 0) = 1.0;
      j(k, 1) = centres[k].x * s - centres[k].y * c;
    }
  };
  double alpha = initialAlpha;
  // For a fixed alpha the best rho is the weighted mean of n.c_k + r_k.
  double rho = 0;
  for (Eigen::Index k = 0; k < n; ++k)
    rho += weights(k) *
           (centres[k].x * std::cos(alpha) + centres[k].y * std::sin(alpha) + radii[k]);
  rho /= weights.sum();
  Eigen::VectorXd e(n);
  Eigen::MatrixX2d j(n, 2);
  constexpr int kMaxIterations = 20;
  for (int iteration = 0; iteration < kMaxIterations; ++iteration)
  {
    evaluate(rho, alpha, e, j);
    const Eigen::Matrix2d information = j.transpose() * weights.asDiagonal() * j;
    const Eigen::Vector2d gradient = j.transpose() * weights.asDiagonal() * e;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen(information);
    if (!(eigen.eigenvalues()(0) > 1e-9 * eigen.eigenvalues()(1))) return std::nullopt;
    const Eigen::Vector2d step = -information.ldlt().solve(gradient);
    rho += step(0);
    alpha += step(1);
    if (step.norm() < 1e-10) break;
  }
  evaluate(rho, alpha, e, j);
  const auto covariance = covarianceFromJacobian(j, e, sigma, ResidualScaling::None);
  if (!covariance || !std::isfinite(rho) || !std::isfinite(alpha)) return std::nullopt;
  FittedLine line{rho, alpha, *covariance, weightedSquaredSum(e, sigma), int(n) - 2};
  normalise(line);
  return line;
}

std::optional<FittedLine> fitLineHybrid(const std::vector<Point2>& axisPoints,
                                        const std::vector<Point2>& centres,
                                        const std::vector<double>& radii,
                                        const std::vector<double>& sigmas)
{
  checkSizes(centres.size(), radii.size(), "fitLineHybrid");
  checkSizes(centres.size(), sigmas.size(), "fitLineHybrid");
  const auto direction = fitLineThroughPoints(axisPoints, sigmas);
  if (!direction) return std::nullopt;
  const double alpha = direction->alpha, c = std::cos(alpha), s = std::sin(alpha);
  double rho = 0, totalWeight = 0, rhoSlope = 0;  // rhoSlope = d rho / d alpha
  for (std::size_t k = 0; k < centres.size(); ++k)
  {
    const double w = 1.0 / (sigmas[k] * sigmas[k]);
    rho += w * (centres[k].x * c + centres[k].y * s + radii[k]);
    rhoSlope += w * (-centres[k].x * s + centres[k].y * c);
    totalWeight += w;
  }
  rho /= totalWeight;
  rhoSlope /= totalWeight;
  const double alphaVariance = direction->covariance(1, 1);
  FittedLine line;
  line.rho = rho;
  line.alpha = alpha;
  line.covariance << 1.0 / totalWeight + rhoSlope * rhoSlope * alphaVariance,
      rhoSlope * alphaVariance, rhoSlope * alphaVariance, alphaVariance;
  for (std::size_t k = 0; k < centres.size(); ++k)
  {
    const double residual = rho - centres[k].x * c - centres[k].y * s - radii[k];
    line.residualChiSquare += residual * residual / (sigmas[k] * sigmas[k]);
  }
  line.residualDof = int(centres.size()) - 2;
  normalise(line);
  return line;
}

std::optional<Point2> rayMeetsLine(const Point2& origin, double bearing, double rho,
                                   double alpha)
{
  const double nx = std::cos(alpha), ny = std::sin(alpha);
  const double towardLine = nx * std::cos(bearing) + ny * std::sin(bearing);
  if (std::abs(towardLine) < 1e-9) return std::nullopt;
  const double t = (rho - nx * origin.x - ny * origin.y) / towardLine;
  if (!(t > 0)) return std::nullopt;
  return Point2{origin.x + t * std::cos(bearing), origin.y + t * std::sin(bearing)};
}

}  // namespace sonarslam::detect
