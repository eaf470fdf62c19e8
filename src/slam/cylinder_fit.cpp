#include "slam/cylinder_fit.h"

#include <sonarslam/core/angle.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace sonarslam::slam
{
namespace
{
/// A pseudo-angle of a non-zero vector: in [-2, 2], increasing with its atan2 (its position
/// on the diamond |x| + |y| = 1), without trigonometry.
double pseudoAngle(const Eigen::Vector2d& d)
{
  const double p = d.y() / (std::abs(d.x()) + std::abs(d.y()));
  if (d.x() >= 0) return p;
  return d.y() >= 0 ? 2 - p : -2 - p;
}

/// The counter-clockwise turn from unit vector a to unit vector b, as a key increasing with
/// it over [0, 2 pi): 1 - cos in [0, 2] up to a half turn, 3 + cos in (2, 4) beyond.
double turnKey(const Eigen::Vector2d& a, const Eigen::Vector2d& b)
{
  const double cross = a.x() * b.y() - a.y() * b.x(), dot = a.dot(b);
  return cross >= 0 ? 1 - dot : 3 + dot;
}
}  // namespace

double directionSpan(const std::vector<Eigen::Vector2d>& directions)
{
  if (directions.size() < 2) return 0.0;
  // A radius refit takes it over every reading of the landmark at each of its updates: the
  // directions are ordered by pseudo-angle and the gaps compared by a key, so only the largest
  // gap costs an atan2 (n of them were a fifth of a readings step at 100 landmarks).
  std::vector<std::pair<double, std::size_t>> order;
  order.reserve(directions.size());
  for (std::size_t k = 0; k < directions.size(); ++k) order.emplace_back(pseudoAngle(directions[k]), k);
  std::sort(order.begin(), order.end());
  // The largest gap between neighbouring directions (the wrap-around one, from the last back
  // to the first, included) is what the smallest holding arc leaves out.
  const Eigen::Vector2d& first = directions[order.front().second];
  const Eigen::Vector2d& last = directions[order.back().second];
  // Every direction the same: the wrap-around gap is the whole turn.
  if (order.front().first == order.back().first) return 0.0;
  const Eigen::Vector2d* from = &last;
  const Eigen::Vector2d* to = &first;
  double largest = turnKey(last, first);
  for (std::size_t k = 1; k < order.size(); ++k)
  {
    const Eigen::Vector2d& a = directions[order[k - 1].second];
    const Eigen::Vector2d& b = directions[order[k].second];
    if (const double key = turnKey(a, b); key > largest)
    {
      largest = key;
      from = &a;
      to = &b;
    }
  }
  double gap = std::atan2(from->x() * to->y() - from->y() * to->x(), from->dot(*to));
  if (gap < 0) gap += 2 * kPi;
  return 2 * kPi - gap;
}

CylinderFit fitCylinder(const std::vector<CylinderView>& views, const Eigen::Vector2d& centreGuess,
                        double pointSigma, double minSpan, double maxRadius)
{
  CylinderFit fit;
  fit.centre = centreGuess;
  if (views.empty()) return fit;
  std::vector<Eigen::Vector2d> u(views.size(), Eigen::Vector2d::Zero());
  Eigen::Vector2d meanSurface = Eigen::Vector2d::Zero();
  for (const auto& v : views) meanSurface += v.surface;
  meanSurface /= double(views.size());
  // The directions depend on the centre only weakly (|t - c| >> r): each round shrinks the
  // centre's error by about r / |t - c|; stop when it no longer moves.
  for (int round = 0; round < 30; ++round)
  {
    const Eigen::Vector2d previous = fit.centre;
    std::vector<Eigen::Vector2d> seen;
    for (std::size_t k = 0; k < views.size(); ++k)
    {
      const Eigen::Vector2d d = views[k].viewpoint - fit.centre;
      u[k] = d.norm() > 1e-9 ? Eigen::Vector2d(d.normalized()) : Eigen::Vector2d::Zero();
      if (u[k].squaredNorm() > 0) seen.push_back(u[k]);
    }
    fit.span = directionSpan(seen);
    // Normal equations of q_k = [I u_k] (c, r): N = sum [I u; u^T u^T u], b = sum [q; u^T q].
    Eigen::Matrix3d N = Eigen::Matrix3d::Zero();
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
    Eigen::Vector2d sumU = Eigen::Vector2d::Zero();
    for (std::size_t k = 0; k < views.size(); ++k)
    {
      Eigen::Matrix<double, 2, 3> A;
      A << Eigen::Matrix2d::Identity(), u[k];
      N += A.transpose() * A;
      b += A.transpose() * views[k].surface;
      sumU += u[k];
    }
    const double n = double(views.size());
    fit.meanDirection = sumU / n;
    // The radius's information: the Schur complement of the centre, n - |sum u|^2 / n.
    const double radiusInformation = N(2, 2) - sumU.squaredNorm() / n;
    double radius = 0;
    if (radiusInformation > 1e-9 * n)
    {
      const Eigen::Vector3d x = N.ldlt().solve(b);
      radius = x[2];
      fit.radiusSigma = pointSigma / std::sqrt(radiusInformation);
    }
    else
      fit.radiusSigma = std::numeric_limits<double>::infinity();
    fit.radius = std::clamp(radius, 0.0, maxRadius);
    // The centre for the clamped radius: the mean of q_k - r u_k.
    fit.centre = meanSurface - fit.radius * fit.meanDirection;
    if ((fit.centre - previous).norm() < 1e-10) break;
  }
  fit.trusted = views.size() >= 3 && fit.span >= minSpan && std::isfinite(fit.radiusSigma);
  return fit;
}

CylinderFit fitCylinderToRanges(const std::vector<CylinderRange>& ranges,
                                const Eigen::Vector2d& centreGuess, double radiusPriorSigma,
                                double minSpan, double maxRadius, double maxTrustedSigma)
{
  CylinderFit fit;
  fit.centre = centreGuess;
  fit.radiusSigma = std::numeric_limits<double>::infinity();
  if (ranges.empty()) return fit;
  // Gauss-Newton on (c, r), or on c alone with r held where it is. Returns the normal matrix
  // at the solution (of (c, r) in either case).
  const auto solve = [&](Eigen::Vector2d& c, double& r, bool holdRadius) {
    Eigen::Matrix3d N = Eigen::Matrix3d::Zero();
    for (int iteration = 0; iteration < 50; ++iteration)
    {
      N.setZero();
      Eigen::Vector3d g = Eigen::Vector3d::Zero();
      for (const auto& k : ranges)
      {
        const Eigen::Vector2d d = c - k.viewpoint;
        const double distance = d.norm();
        if (distance < 1e-9 || !(k.variance > 0)) continue;
        const Eigen::Vector3d J(d.x() / distance, d.y() / distance, -1.0);  // of the residual
        const double e = distance - r - k.range, w = 1.0 / k.variance;
        N += w * J * J.transpose();
        g += w * J * e;
      }
      // The prior r ~ N(0, radiusPriorSigma^2): a radius the directions barely tell apart from
      // the centre stays near 0 (a point) instead of following the readings' noise.
      N(2, 2) += 1.0 / (radiusPriorSigma * radiusPriorSigma);
      g[2] += r / (radiusPriorSigma * radiusPriorSigma);
      Eigen::Vector3d step = Eigen::Vector3d::Zero();
      if (holdRadius)
        step.head<2>() = -N.topLeftCorner<2, 2>().ldlt().solve(g.head<2>());
      else
        step = -N.ldlt().solve(g);
      if (!step.allFinite()) break;
      c += step.head<2>();
      r += step[2];
      if (step.norm() < 1e-10) break;
    }
    return N;
  };
  Eigen::Vector2d c = centreGuess;
  double r = 0;
  Eigen::Matrix3d N = solve(c, r, false);
  if (!(r >= 0 && r <= maxRadius) || !c.allFinite())
  {
    c = centreGuess;
    r = std::isfinite(r) && r > maxRadius ? maxRadius : 0.0;
    N = solve(c, r, true);
  }
  fit.centre = c;
  fit.radius = r;
  // r's marginal information: the Schur complement of the centre's block.
  const Eigen::Matrix2d Ncc = N.topLeftCorner<2, 2>();
  const double radiusInformation =
      N(2, 2) - N.block<1, 2>(2, 0) * Ncc.ldlt().solve(N.block<2, 1>(0, 2));
  if (std::abs(Ncc.determinant()) > 0 && radiusInformation > 1e-9 * N(2, 2))
    fit.radiusSigma = 1.0 / std::sqrt(radiusInformation);
  std::vector<Eigen::Vector2d> seen;
  Eigen::Vector2d sumU = Eigen::Vector2d::Zero();
  for (const auto& k : ranges)
  {
    const Eigen::Vector2d d = k.viewpoint - c;
    if (d.norm() < 1e-9) continue;
    seen.push_back(d.normalized());
    sumU += seen.back();
  }
  fit.span = directionSpan(seen);
  fit.meanDirection = seen.empty() ? Eigen::Vector2d::Zero() : Eigen::Vector2d(sumU / double(seen.size()));
  fit.trusted = ranges.size() >= 3 && fit.span >= minSpan && std::isfinite(fit.radiusSigma) &&
                fit.radiusSigma <= maxTrustedSigma;
  return fit;
}

}  // namespace sonarslam::slam
