#include <sonarslam/core/angle.h>
#include <sonarslam/detect/arc_intersection.h>

#include <algorithm>
#include <cmath>

namespace sonarslam::detect
{
namespace
{
/// The circle crossings of intersectCircles() into `out`; returns how many. The one place the
/// crossing points are computed, so that the fast test's points are the exact test's.
int circleCrossings(const Point2& centreA, double radiusA, const Point2& centreB, double radiusB,
                    double tangentTolerance, Point2 (&out)[2])
{
  const double dx = centreB.x - centreA.x, dy = centreB.y - centreA.y;
  const double d = std::hypot(dx, dy);
  if (d <= tangentTolerance) return 0;                               // concentric
  if (d > radiusA + radiusB + tangentTolerance) return 0;            // disjoint
  if (d < std::abs(radiusA - radiusB) - tangentTolerance) return 0;  // nested
  // Foot of the common chord on the centre line, at distance `a` from centre A.
  const double a = (radiusA * radiusA - radiusB * radiusB + d * d) / (2.0 * d);
  const double ux = dx / d, uy = dy / d;
  const Point2 foot{centreA.x + a * ux, centreA.y + a * uy};
  const double halfChordSquared = radiusA * radiusA - a * a;
  // Touching circles: rounding may leave the half chord slightly imaginary or tiny.
  if (halfChordSquared <= tangentTolerance * tangentTolerance)
  {
    out[0] = foot;
    return 1;
  }
  const double h = std::sqrt(halfChordSquared);
  out[0] = {foot.x - h * uy, foot.y + h * ux};
  out[1] = {foot.x + h * uy, foot.y - h * ux};
  return 2;
}

constexpr double kTangentTolerance = 1e-9;  // intersectCircles' default, which intersectArcs uses
/// Relative width of the band around a fast comparison's boundary inside which the exact
/// test decides: rounding errors of either way are below 1e-15 relative.
constexpr double kUndecided = 1e-9;
/// The same for the angle of a pair from its centres and radii alone, before the crossings
/// are computed: the crossing points' own angle differs from it by their rounding (below
/// 1e-12 for centres at least 1e-3 r apart), and this margin is far above that.
constexpr double kFlatPairMargin = 1e-6;

/// Whether the point at radius vector (vx, vy), of length n, from the centre of `arc` lies
/// inside its extent: 1 yes, 0 no, -1 too close to the edge to tell without atan2.
int insideExtent(const ArcBounds& bounds, double vx, double vy, double n)
{
  if (!bounds.valid || !(n > 0.0)) return -1;
  const double t = vx * bounds.axisX + vy * bounds.axisY - bounds.cosHalfAperture * n;
  if (t > kUndecided * n) return 1;
  if (t < -kUndecided * n) return 0;
  return -1;
}
}  // namespace

std::vector<Point2> intersectCircles(const Point2& centreA, double radiusA, const Point2& centreB,
                                     double radiusB, double tangentTolerance)
{
  Point2 points[2];
  const int n = circleCrossings(centreA, radiusA, centreB, radiusB, tangentTolerance, points);
  return std::vector<Point2>(points, points + n);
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

ArcBounds ArcBounds::of(const SonarArc& arc)
{
  ArcBounds bounds;
  const double r = arc.radius, half = arc.halfAperture;
  if (!(half >= 0.0 && half <= kPi) || !(r >= 0.0) || !std::isfinite(r) ||
      !std::isfinite(arc.centre.x) || !std::isfinite(arc.centre.y) || !std::isfinite(arc.axis))
    return bounds;
  bounds.axisX = std::cos(arc.axis);
  bounds.axisY = std::sin(arc.axis);
  bounds.cosHalfAperture = std::cos(half);
  // The arc's extreme coordinates: its two ends (the axis turned by -+half), and the circle's
  // leftmost, lowest, rightmost and topmost points where they lie inside the extent (taken
  // when near its edge too: a larger box only sends more pairs to the exact computation).
  const double c = bounds.cosHalfAperture, s = std::sin(half);
  const double ux = bounds.axisX, uy = bounds.axisY;
  const Point2 ends[2] = {
      {arc.centre.x + r * (c * ux + s * uy), arc.centre.y + r * (c * uy - s * ux)},
      {arc.centre.x + r * (c * ux - s * uy), arc.centre.y + r * (c * uy + s * ux)}};
  bounds.minX = std::min(ends[0].x, ends[1].x);
  bounds.maxX = std::max(ends[0].x, ends[1].x);
  bounds.minY = std::min(ends[0].y, ends[1].y);
  bounds.maxY = std::max(ends[0].y, ends[1].y);
  const auto reaches = [&](double direction) {
    return std::abs(angleDifference(direction, arc.axis)) <= half + 1e-6;
  };
  if (reaches(0.0)) bounds.maxX = arc.centre.x + r;
  if (reaches(kPi / 2)) bounds.maxY = arc.centre.y + r;
  if (reaches(kPi)) bounds.minX = arc.centre.x - r;
  if (reaches(-kPi / 2)) bounds.minY = arc.centre.y - r;
  const double margin = 1e-6 + 1e-9 * (std::abs(arc.centre.x) + std::abs(arc.centre.y) + r);
  bounds.minX -= margin;
  bounds.minY -= margin;
  bounds.maxX += margin;
  bounds.maxY += margin;
  bounds.valid = true;
  return bounds;
}

ArcCrossingTest::ArcCrossingTest(std::optional<double> minAngle) : minAngle_(minAngle)
{
  if (minAngle_ && *minAngle_ >= 0.0 && *minAngle_ <= kPi / 2)
  {
    fastAngle_ = true;
    cosMinAngle_ = std::cos(*minAngle_);
  }
}

int ArcCrossingTest::crossings(const SonarArc& a, const ArcBounds& boundsA, const SonarArc& b,
                               const ArcBounds& boundsB, Point2 (&out)[2]) const
{
  // Every crossing lies on both arcs, hence in both boxes.
  if (boundsA.valid && boundsB.valid &&
      (boundsA.maxX < boundsB.minX || boundsB.maxX < boundsA.minX ||
       boundsA.maxY < boundsB.minY || boundsB.maxY < boundsA.minY))
    return 0;
  // Circles clearly apart or one clearly inside the other (squared distances, with a relative
  // margin that dwarfs the rounding of hypot() in circleCrossings).
  const double dx = b.centre.x - a.centre.x, dy = b.centre.y - a.centre.y;
  const double d2 = dx * dx + dy * dy;
  const double apart = a.radius + b.radius + kTangentTolerance;
  if (d2 > apart * apart * (1.0 + kUndecided)) return 0;
  const double nested = std::abs(a.radius - b.radius) - kTangentTolerance;
  if (nested > 0.0 && d2 < nested * nested * (1.0 - kUndecided)) return 0;
  // Both crossings of two circles meet at one angle, known from the triangle of the centres
  // and a crossing (law of cosines): the radii's cosine is (r1^2 + r2^2 - d^2) / (2 r1 r2).
  // A pair clearly too flat for theta_t is rejected before its crossings are computed (the
  // most common pair: one transducer's successive readings of a surface). Not for centres
  // under 1e-3 r apart, where the crossing points' rounding grows as 1/d.
  const double r1r2 = a.radius * b.radius;
  if (fastAngle_ && r1r2 > 0.0 &&
      d2 > 1e-6 * std::max(a.radius * a.radius, b.radius * b.radius))
  {
    const double cosine =
        std::abs(a.radius * a.radius + b.radius * b.radius - d2) / (2.0 * r1r2);
    if (cosine > cosMinAngle_ + kFlatPairMargin) return 0;
  }

  Point2 points[2];
  const int found =
      circleCrossings(a.centre, a.radius, b.centre, b.radius, kTangentTolerance, points);
  int kept = 0;
  for (int k = 0; k < found; ++k)
  {
    const Point2& p = points[k];
    const double ax = p.x - a.centre.x, ay = p.y - a.centre.y;
    const double bx = p.x - b.centre.x, by = p.y - b.centre.y;
    const double na = std::sqrt(ax * ax + ay * ay), nb = std::sqrt(bx * bx + by * by);
    int inA = insideExtent(boundsA, ax, ay, na);
    if (inA < 0) inA = a.containsBearing(std::atan2(ay, ax)) ? 1 : 0;
    if (inA == 0) continue;
    int inB = insideExtent(boundsB, bx, by, nb);
    if (inB < 0) inB = b.containsBearing(std::atan2(by, bx)) ? 1 : 0;
    if (inB == 0) continue;
    if (minAngle_)
    {
      int sharp = -1;  // theta_int > minAngle: 1 yes, 0 no, -1 undecided
      const double norms = na * nb;
      if (fastAngle_ && norms > 0.0)
      {
        const double cosine = std::abs(ax * bx + ay * by) / norms;
        if (cosine < cosMinAngle_ - kUndecided) sharp = 1;
        else if (cosine > cosMinAngle_ + kUndecided) sharp = 0;
      }
      if (sharp < 0) sharp = intersectionAngle(a.centre, b.centre, p) > *minAngle_ ? 1 : 0;
      if (sharp == 0) continue;
    }
    out[kept++] = p;
  }
  return kept;
}

}  // namespace sonarslam::detect
