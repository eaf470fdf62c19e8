#pragma once
/// Small vector helpers for the simulator's plane geometry (private to src/sim).

#include <sonarslam/core/pose.h>

#include <algorithm>
#include <cmath>
#include <optional>

namespace sonarslam::sim::geometry
{
/// Points closer than this (metres) are the same point; faces meet when their ends are this close.
constexpr double kCoincidence = 1e-6;
/// Sines of angles below this are parallel (numerical zero, not a tuning threshold).
constexpr double kParallel = 1e-9;

inline double dot(const Point2& a, const Point2& b) { return a.x * b.x + a.y * b.y; }
/// z component of the 3D cross product: positive when b lies counter-clockwise of a.
inline double cross(const Point2& a, const Point2& b) { return a.x * b.y - a.y * b.x; }
inline double norm(const Point2& a) { return std::hypot(a.x, a.y); }
inline Point2 unit(const Point2& a) { return a / norm(a); }
/// `a` turned 90 degrees counter-clockwise.
inline Point2 leftPerpendicular(const Point2& a) { return {-a.y, a.x}; }
inline Point2 headingVector(double heading) { return {std::cos(heading), std::sin(heading)}; }
inline double bearing(const Point2& from, const Point2& to)
{
  return std::atan2(to.y - from.y, to.x - from.x);
}

/// Where the segment p0->p1 meets the segment q0->q1: the fraction along p (0 at p0, 1 at p1),
/// when they cross or touch; nothing for parallel or disjoint segments.
inline std::optional<double> segmentIntersection(const Point2& p0, const Point2& p1,
                                                 const Point2& q0, const Point2& q1)
{
  const Point2 r = p1 - p0, s = q1 - q0;
  const double denominator = cross(r, s);
  if (std::abs(denominator) <= kParallel * norm(r) * norm(s)) return std::nullopt;
  const double alongP = cross(q0 - p0, s) / denominator;
  const double alongQ = cross(q0 - p0, r) / denominator;
  if (alongP < 0 || alongP > 1 || alongQ < 0 || alongQ > 1) return std::nullopt;
  return alongP;
}

/// Shortest distance from `c` to the segment a->b.
inline double distanceToSegment(const Point2& c, const Point2& a, const Point2& b)
{
  const Point2 ab = b - a;
  const double lengthSquared = dot(ab, ab);
  double t = lengthSquared > 0 ? dot(c - a, ab) / lengthSquared : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return norm(c - (a + ab * t));
}

}  // namespace sonarslam::sim::geometry
