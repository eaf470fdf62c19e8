#pragma once
// The wall (rho, alpha) charts of EkfSlamFilter's state: each wall's state entries are written
// about an anchor point (LandmarkInfo::anchor; [slam] wall_anchor), and these carry a wall
// between the filter frame and its anchored entries.

#include "slam/observation_models.h"

#include <cmath>
#include <utility>

namespace sonarslam::slam
{
/// The wall (rho, alpha) of the state entries `y` written about the anchor `a`
/// (LandmarkInfo::anchor): n(alpha) . x = y_rho + n(alpha) . a.
inline Vector2 unanchored(const Vector2& y, const Vector2& a)
{
  return {y.x() + std::cos(y.y()) * a.x() + std::sin(y.y()) * a.y(), y.y()};
}

/// The state entries of the wall `line` written about the anchor `a` (unanchored's inverse).
inline Vector2 anchoredAt(const Vector2& line, const Vector2& a) { return unanchored(line, -a); }

/// d unanchored(y, a) / dy at direction alpha: rho gains n'(alpha) . a per radian.
inline Matrix2 anchorJacobianAt(double alpha, const Vector2& a)
{
  Matrix2 J = Matrix2::Identity();
  J(0, 1) = -std::sin(alpha) * a.x() + std::cos(alpha) * a.y();
  return J;
}

/// A wall `line` of the filter frame with covariance `covariance` as the state holds it,
/// written about `anchor`: the mean and the covariance carried by the change of chart.
inline std::pair<Vector2, Matrix2> wallIntoState(const Vector2& line, const Matrix2& covariance,
                                                 const Vector2& anchor)
{
  const Vector2 y = anchoredAt(line, anchor);
  const Matrix2 toState = anchorJacobianAt(y.y(), -anchor);
  return {y, toState * covariance * toState.transpose()};
}

}  // namespace sonarslam::slam
