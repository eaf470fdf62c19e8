// Arc-arc intersection and the intersection angle, on cases solvable by hand.
#include <gtest/gtest.h>
#include <sonarslam/core/angle.h>
#include <sonarslam/detect/arc_intersection.h>

#include <cmath>

using namespace sonarslam;
using namespace sonarslam::detect;

namespace
{
SonarArc arc(double cx, double cy, double radius, double axisDeg, double halfApertureDeg = 11.25)
{
  return SonarArc{{cx, cy}, radius, degToRad(axisDeg), degToRad(halfApertureDeg)};
}
}  // namespace

TEST(DetectArcIntersection, CrossingCirclesMeetAtTheThreeFourFivePoints)
{
  // Centres 6 apart, radii 5: the chord foot is 3 from each centre, half chord sqrt(25-9) = 4.
  const auto points = intersectCircles({0, 0}, 5, {6, 0}, 5);
  ASSERT_EQ(points.size(), 2u);
  EXPECT_NEAR(points[0].x, 3.0, 1e-12);
  EXPECT_NEAR(points[1].x, 3.0, 1e-12);
  EXPECT_NEAR(std::abs(points[0].y), 4.0, 1e-12);
  EXPECT_NEAR(points[0].y, -points[1].y, 1e-12);
}

TEST(DetectArcIntersection, AngleBetweenTangentsEqualsAngleBetweenRadii)
{
  // Radii towards (3, 4): (3, 4)/5 and (-3, 4)/5, cosine 7/25.
  EXPECT_NEAR(intersectionAngle({0, 0}, {6, 0}, {3, 4}), std::acos(7.0 / 25.0), 1e-12);
  // Perpendicular radii: the most stable crossing, 90 degrees.
  EXPECT_NEAR(intersectionAngle({0, 0}, {1, 1}, {1, 0}), kPi / 2, 1e-12);
  // Radii pointing away from each other (external tangency): the tangents coincide, 0.
  EXPECT_NEAR(intersectionAngle({0, 0}, {2, 0}, {1, 0}), 0.0, 1e-12);
}

TEST(DetectArcIntersection, TouchingCirclesMeetOnce)
{
  // External: 1 + 2 = 3 = centre distance, contact on the centre line at x = 1.
  auto points = intersectCircles({0, 0}, 1, {3, 0}, 2);
  ASSERT_EQ(points.size(), 1u);
  EXPECT_NEAR(points[0].x, 1.0, 1e-12);
  EXPECT_NEAR(points[0].y, 0.0, 1e-12);
  // Internal: 3 - 2 = 1 = centre distance, contact at x = 3.
  points = intersectCircles({0, 0}, 3, {1, 0}, 2);
  ASSERT_EQ(points.size(), 1u);
  EXPECT_NEAR(points[0].x, 3.0, 1e-12);
  EXPECT_NEAR(points[0].y, 0.0, 1e-12);
}

TEST(DetectArcIntersection, DisjointNestedAndConcentricCirclesDoNotMeet)
{
  EXPECT_TRUE(intersectCircles({0, 0}, 1, {5, 0}, 1).empty());  // 1 + 1 < 5
  EXPECT_TRUE(intersectCircles({0, 0}, 5, {1, 0}, 1).empty());  // 1 + 1 < 5: inside
  EXPECT_TRUE(intersectCircles({0, 0}, 2, {0, 0}, 2).empty());  // same centre
}

TEST(DetectArcIntersection, KeepsOnlyCrossingsInsideBothAngularExtents)
{
  // (3, 4) lies at 53.13 degrees from (0, 0) and at 126.87 degrees from (6, 0); (3, -4) at
  // -53.13 and -126.87. Arcs aimed at the upper crossing keep it and only it.
  const double up = radToDeg(std::atan2(4.0, 3.0));
  const auto crossings = intersectArcs(arc(0, 0, 5, up), arc(6, 0, 5, 180.0 - up));
  ASSERT_EQ(crossings.size(), 1u);
  EXPECT_NEAR(crossings[0].point.x, 3.0, 1e-12);
  EXPECT_NEAR(crossings[0].point.y, 4.0, 1e-12);
  EXPECT_NEAR(crossings[0].angle, std::acos(7.0 / 25.0), 1e-12);
  // Aim the first arc 20 degrees off (beyond its 11.25 degree half aperture): nothing.
  EXPECT_TRUE(intersectArcs(arc(0, 0, 5, up - 20.0), arc(6, 0, 5, 180.0 - up)).empty());
  // Aim the second arc off: nothing either.
  EXPECT_TRUE(intersectArcs(arc(0, 0, 5, up), arc(6, 0, 5, 180.0 - up + 20.0)).empty());
}

TEST(DetectArcIntersection, ExtentTestWorksAcrossThePiSeam)
{
  // Centres (0, 0) and (0, -6), radii 5 meet at (-4, -3) and (4, -3). From (0, 0), (-4, -3)
  // is at -143.13 degrees: inside an arc on axis 180 with half aperture 45 (135..225 degrees,
  // across the seam), while (4, -3) at -36.87 degrees is not. From (0, -6) it is at 143.13.
  const auto crossings = intersectArcs(arc(0, 0, 5, 180.0, 45.0), arc(0, -6, 5, 143.13));
  ASSERT_EQ(crossings.size(), 1u);
  EXPECT_NEAR(crossings[0].point.x, -4.0, 1e-12);
  EXPECT_NEAR(crossings[0].point.y, -3.0, 1e-12);
}
