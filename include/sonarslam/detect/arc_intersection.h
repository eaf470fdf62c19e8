#pragma once
/// Where two sonar arcs cross, and how sharply (the TBF triangulation step, paper section II).

#include <sonarslam/core/pose.h>
#include <sonarslam/core/sonar_arc.h>

#include <optional>
#include <vector>

namespace sonarslam::detect
{
/// The points common to two circles (centre, radius): none when they are disjoint, nested or
/// concentric, one when they touch (within `tangentTolerance` metres), two when they cross.
std::vector<Point2> intersectCircles(const Point2& centreA, double radiusA, const Point2& centreB,
                                     double radiusB, double tangentTolerance = 1e-9);

/// The angle between the tangents of two circles at a common point `p`, in [0, pi/2]. A
/// tangent is perpendicular to its radius, so this is the (unsigned, line-to-line) angle
/// between the two radii towards `p`. It is the paper's theta_int (equation 1): near zero the
/// crossing point slides far along the arcs when a range changes slightly (an unstable
/// intersection), near 90 degrees it barely moves.
double intersectionAngle(const Point2& centreA, const Point2& centreB, const Point2& p);

/// One crossing of two arcs.
struct ArcIntersection
{
  Point2 point;
  double angle = 0;  ///< theta_int, see intersectionAngle().
};

/// The crossings of two arcs: the circle intersections that lie inside both arcs' angular
/// extents (bearing from each centre within its half aperture of its axis).
std::vector<ArcIntersection> intersectArcs(const SonarArc& a, const SonarArc& b);

/// What the fast crossing test (ArcCrossingTest) needs of an arc, worked out once per arc
/// rather than once per pair: the beam axis as a unit vector, the cosine of the half aperture
/// and an axis-aligned box that holds the whole arc, widened by a margin (1 um + 1e-9 of the
/// coordinates) far above the rounding error of any computed crossing point.
struct ArcBounds
{
  /// False when not worked out (default-constructed) or when the arc is degenerate (half
  /// aperture outside [0, pi], a negative or non-finite radius or centre): the test then
  /// decides every crossing of the arc the exact way.
  bool valid = false;
  double axisX = 0, axisY = 0;  ///< cos and sin of the beam axis.
  double cosHalfAperture = 0;
  double minX = 0, minY = 0, maxX = 0, maxY = 0;  ///< The widened box around the arc.

  static ArcBounds of(const SonarArc& arc);
};

/// The crossings TBF keeps from a pair of arcs, without trigonometry for most pairs, with
/// results identical bit for bit to intersectArcs() followed by the stable-intersection filter
/// (angle > minAngle):
/// - pairs whose boxes (ArcBounds) do not overlap, or whose circles are clearly disjoint or
///   nested (centre distance against r1 + r2 and |r1 - r2|, squared), are rejected at once;
/// - the others get their circle crossings from the very code intersectCircles() runs, so the
///   points are the same numbers;
/// - a point is inside an arc's extent when its radius vector's projection on the axis unit
///   vector exceeds cos(half aperture) times its length, and the intersection angle passes
///   when the cosine between the radii is below cos(minAngle); only when either comparison
///   is within 1e-9 (relative) of its boundary, where rounding could decide it, is it
///   redone the exact way (atan2 and the angle wrap; acos).
class ArcCrossingTest
{
 public:
  /// `minAngle` (radians): keep only crossings with theta_int > minAngle, as TBF's improvement
  /// 1 does; none keeps every crossing inside both extents.
  explicit ArcCrossingTest(std::optional<double> minAngle = std::nullopt);

  /// Writes to `out` the crossing points of `a` and `b` that intersectArcs(a, b) returns and
  /// the angle filter keeps, in intersectArcs' order; returns how many (0, 1 or 2).
  int crossings(const SonarArc& a, const ArcBounds& boundsA, const SonarArc& b,
                const ArcBounds& boundsB, Point2 (&out)[2]) const;

 private:
  std::optional<double> minAngle_;
  bool fastAngle_ = false;  ///< minAngle in [0, pi/2], where its cosine decides.
  double cosMinAngle_ = 0;
};

}  // namespace sonarslam::detect
