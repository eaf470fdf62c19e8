#include "slam/cylinder_fit.h"

#include <sonarslam/core/angle.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

namespace sonarslam::slam
{
double directionSpan(const std::vector<Eigen::Vector2d>& directions)
{
  if (directions.size() < 2) return 0.0;
  std::vector<double> angles;
  angles.reserve(directions.size());
  for (const auto& d : directions) angles.push_back(std::atan2(d.y(), d.x()));
  std::sort(angles.begin(), angles.end());
  // The largest gap between neighbouring directions (the wrap-around one included) is what
  // the smallest holding arc leaves out.
  double largestGap = angles.front() + 2 * kPi - angles.back();
  for (std::size_t k = 1; k < angles.size(); ++k) largestGap = std::max(largestGap, angles[k] - angles[k - 1]);
  return 2 * kPi - largestGap;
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

}  // namespace sonarslam::slam
