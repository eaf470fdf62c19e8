#include <sonarslam/detect/arc_intersection.h>

#include <algorithm>
#include <cmath>

namespace sonarslam::detect
{
std::vector<Point2> intersectCircles(const Point2& centreA, double radiusA, const Point2& centreB,
                                     double radiusB, double tangentTolerance)
{
  const double dx = centreB.x - centreA.x, dy = centreB.y - centreA.y;
  const double d = std::hypot(dx, dy);
  if (d <= tangentTolerance) return {};                                 // concentric
  if (d > radiusA + radiusB + tangentTolerance) return {};              // disjoint
  if (d < std::abs(radiusA - radiusB) - tangentTolerance) return {};    // nested
  // Foot of the common chord on the centre line, at distance `a` from centre A.
  const double a = (radiusA * radiusA - radiusB * radiusB + d * d) / (2.0 * d);
  const double ux = dx / d, uy = dy / d;
  const Point2 foot{centreA.x + a * ux, centreA.y + a * uy};
  const double halfChordSquared = radiusA * radiusA - a * a;
  // Touching circles: rounding may leave the half chord slightly imaginary or tiny.
  if (halfChordSquared <= tangentTolerance * tangentTolerance) return {foot};
  const double h = std::sqrt(halfChordSquared);
  return {{foot.x - h * uy, foot.y + h * ux}, {foot.x + h * uy, foot.y - h * ux}};
}

double intersectionAngle(const Point2& centreA, const Point2& centreB, const Point2& p)
{
  const double ax = p.x - centreA.x, ay = p.y - centreA.y;
  const double bx = p.x - centreB.x, by = p.y - centreB.y;
  const double norms = std::hypot(ax, ay) * std::hypot(bx, by);
  if (norms <= 0.0) return 0.0;
  const double cosine = std::clamp(std::abs(ax * bx + ay * by) / norms, 0.0, 1.0);
  return std::acos(cosine);
}

std::vector<ArcIntersection> intersectArcs(const SonarArc& a, const SonarArc& b)
{
  std::vector<ArcIntersection> crossings;
  for (const Point2& p : intersectCircles(a.centre, a.radius, b.centre, b.radius))
  {
    const double bearingFromA = std::atan2(p.y - a.centre.y, p.x - a.centre.x);
    const double bearingFromB = std::atan2(p.y - b.centre.y, p.x - b.centre.x);
    if (a.containsBearing(bearingFromA) && b.containsBearing(bearingFromB))
      crossings.push_back({p, intersectionAngle(a.centre, b.centre, p)});
  }
  return crossings;
}

}  // namespace sonarslam::detect
