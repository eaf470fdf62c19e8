#include "detect/point_estimate.h"

#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>

namespace sonarslam::detect
{
std::vector<std::size_t> largestCluster(const std::vector<Point2>& points, double gate)
{
  std::vector<std::size_t> best;
  double bestSpread = 0;
  for (std::size_t seed = 0; seed < points.size(); ++seed)
  {
    std::vector<std::size_t> members;
    double spread = 0;
    for (std::size_t j = 0; j < points.size(); ++j)
    {
      const double d = std::hypot(points[j].x - points[seed].x, points[j].y - points[seed].y);
      if (d <= gate)
      {
        members.push_back(j);
        spread += d;
      }
    }
    if (members.size() > best.size() || (members.size() == best.size() && spread < bestSpread))
    {
      best = std::move(members);
      bestSpread = spread;
    }
  }
  return best;
}

PositionEstimate averageOfIntersections(const std::vector<Point2>& points, double stdFloor)
{
  if (points.empty()) throw std::invalid_argument("averageOfIntersections: no points");
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& p : points) mean += Eigen::Vector2d(p.x, p.y);
  mean /= static_cast<double>(points.size());
  Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
  for (const auto& p : points)
  {
    const Eigen::Vector2d e = Eigen::Vector2d(p.x, p.y) - mean;
    scatter += e * e.transpose();
  }
  if (points.size() > 1) scatter /= static_cast<double>(points.size() - 1);
  PositionEstimate estimate;
  estimate.position = {mean.x(), mean.y()};
  estimate.covariance = scatter + stdFloor * stdFloor * Eigen::Matrix2d::Identity();
  return estimate;
}

std::optional<PositionEstimate> triangulateArcs(const std::vector<SonarArc>& arcs,
                                                const Point2& initial, double rangeStd,
                                                double stdFloor)
{
  if (arcs.size() < 2) return std::nullopt;
  constexpr int kMaxIterations = 10;
  constexpr double kConvergedStep = 1e-6;        // metres
  constexpr double kMinInformationRatio = 1e-4;  // smallest/largest eigenvalue of J^T J
  Eigen::Vector2d p(initial.x, initial.y);
  Eigen::Matrix2d information = Eigen::Matrix2d::Zero();
  for (int iteration = 0; iteration < kMaxIterations; ++iteration)
  {
    information.setZero();
    Eigen::Vector2d gradient = Eigen::Vector2d::Zero();
    for (const auto& arc : arcs)
    {
      const Eigen::Vector2d offset = p - Eigen::Vector2d(arc.centre.x, arc.centre.y);
      const double distance = offset.norm();
      if (distance <= 1e-9) return std::nullopt;
      const Eigen::Vector2d jacobian = offset / distance;  // d|p - c| / dp
      const double residual = distance - arc.radius;
      information += jacobian * jacobian.transpose();
      gradient += jacobian * residual;
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen(information);
    if (eigen.eigenvalues()(0) < kMinInformationRatio * eigen.eigenvalues()(1))
      return std::nullopt;
    const Eigen::Vector2d step = -information.ldlt().solve(gradient);
    p += step;
    if (step.norm() < kConvergedStep) break;
  }
  PositionEstimate estimate;
  estimate.position = {p.x(), p.y()};
  estimate.covariance = rangeStd * rangeStd * information.inverse() +
                        stdFloor * stdFloor * Eigen::Matrix2d::Identity();
  return estimate;
}

void addRadialUncertainty(PositionEstimate& estimate, const Point2& viewpoint, double radialStd)
{
  const Eigen::Vector2d lineOfSight(estimate.position.x - viewpoint.x,
                                    estimate.position.y - viewpoint.y);
  const double length = lineOfSight.norm();
  if (length <= 1e-9) return;
  const Eigen::Vector2d radial = lineOfSight / length;
  estimate.covariance += radialStd * radialStd * radial * radial.transpose();
}

}  // namespace sonarslam::detect
