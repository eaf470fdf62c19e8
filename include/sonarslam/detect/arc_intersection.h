#pragma once
/// Where two sonar arcs cross, and how sharply (the TBF triangulation step, paper section II).

#include <sonarslam/core/pose.h>
#include <sonarslam/core/sonar_arc.h>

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

}  // namespace sonarslam::detect
