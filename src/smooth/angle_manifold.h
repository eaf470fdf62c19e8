#pragma once
// Private to the smooth stage (Ceres headers stay out of the public ones).
// Parameter blocks whose last entry is an angle: a robot pose (x, y, theta) and a world line
// (rho, alpha). Their updates wrap the angle into (-pi, pi], so the solver never sees the
// 2 pi jump, and Minus takes the short way round.

#include <ceres/autodiff_manifold.h>
#include <ceres/jet.h>

#include <cmath>

namespace sonarslam::smooth::detail
{
/// wrapToPi for doubles and for Ceres Jets (atan2 of sine and cosine is smooth everywhere).
template <typename T>
T wrapAngle(const T& angle)
{
  using std::atan2;
  using std::cos;
  using std::sin;
  return atan2(sin(angle), cos(angle));
}

/// Plus and Minus of R^(N-1) x SO(2): Euclidean in the first N-1 entries, wrapped in the last.
template <int N>
struct LastEntryIsAngle
{
  template <typename T>
  bool Plus(const T* x, const T* delta, T* xPlusDelta) const
  {
    for (int i = 0; i + 1 < N; ++i) xPlusDelta[i] = x[i] + delta[i];
    xPlusDelta[N - 1] = wrapAngle(x[N - 1] + delta[N - 1]);
    return true;
  }

  template <typename T>
  bool Minus(const T* y, const T* x, T* yMinusX) const
  {
    for (int i = 0; i + 1 < N; ++i) yMinusX[i] = y[i] - x[i];
    yMinusX[N - 1] = wrapAngle(y[N - 1] - x[N - 1]);
    return true;
  }
};

/// The manifold of a pose block (x, y, theta).
inline ceres::Manifold* newPoseManifold()
{
  return new ceres::AutoDiffManifold<LastEntryIsAngle<3>, 3, 3>;
}

/// The manifold of a world line block (rho, alpha).
inline ceres::Manifold* newLineManifold()
{
  return new ceres::AutoDiffManifold<LastEntryIsAngle<2>, 2, 2>;
}

}  // namespace sonarslam::smooth::detail
