// Arc-arc intersection and the intersection angle, on cases solvable by hand.
#include <gtest/gtest.h>
#include <sonarslam/core/angle.h>
#include <sonarslam/detect/arc_intersection.h>

#include <cmath>
#include <cstring>
#include <optional>
#include <random>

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

namespace
{
/// What TBF kept before ArcCrossingTest: intersectArcs(), then the angle filter.
std::vector<Point2> referenceCrossings(const SonarArc& a, const SonarArc& b,
                                       std::optional<double> minAngle)
{
  std::vector<Point2> kept;
  for (const ArcIntersection& c : intersectArcs(a, b))
    if (!minAngle || c.angle > *minAngle) kept.push_back(c.point);
  return kept;
}

/// True when the fast test gives the reference's points, in its order, bit for bit.
::testing::AssertionResult sameCrossings(const SonarArc& a, const SonarArc& b,
                                         std::optional<double> minAngle)
{
  const std::vector<Point2> expected = referenceCrossings(a, b, minAngle);
  Point2 got[2];
  const int n = ArcCrossingTest(minAngle).crossings(a, ArcBounds::of(a), b, ArcBounds::of(b), got);
  if (std::size_t(n) != expected.size())
    return ::testing::AssertionFailure() << n << " crossings instead of " << expected.size();
  for (int k = 0; k < n; ++k)
    if (std::memcmp(&got[k].x, &expected[k].x, sizeof(double)) != 0 ||
        std::memcmp(&got[k].y, &expected[k].y, sizeof(double)) != 0)
      return ::testing::AssertionFailure() << "crossing " << k << " differs";
  return ::testing::AssertionSuccess();
}
}  // namespace

TEST(DetectArcIntersection, BoundsHoldTheWholeArc)
{
  // An arc across the pi seam (axis 180, half aperture 45) reaches the circle's leftmost point
  // (-5, 0) and ends at 135 and 225 degrees: x in [-5, -3.54], y in [-3.54, 3.54].
  const ArcBounds b = ArcBounds::of(arc(0, 0, 5, 180.0, 45.0));
  ASSERT_TRUE(b.valid);
  const double end = 5 * std::sqrt(0.5);
  EXPECT_NEAR(b.minX, -5.0, 2e-6);
  EXPECT_NEAR(b.maxX, -end, 2e-6);
  EXPECT_NEAR(b.minY, -end, 2e-6);
  EXPECT_NEAR(b.maxY, end, 2e-6);
  EXPECT_LT(b.minX, -5.0);  // widened, never narrowed
  EXPECT_NEAR(b.axisX, -1.0, 1e-15);
  EXPECT_NEAR(b.cosHalfAperture, std::sqrt(0.5), 1e-15);
  // Every point of a narrow arc lies inside its box.
  const SonarArc narrow = arc(1, -2, 3, 33.0);
  const ArcBounds n = ArcBounds::of(narrow);
  for (double t = -1.0; t <= 1.0; t += 0.01)
  {
    const Point2 p = narrow.pointAt(narrow.axis + t * narrow.halfAperture);
    EXPECT_TRUE(p.x >= n.minX && p.x <= n.maxX && p.y >= n.minY && p.y <= n.maxY) << t;
  }
  // A degenerate arc gets no bounds: the test then decides the exact way.
  EXPECT_FALSE(ArcBounds::of(arc(0, 0, 5, 0.0, 200.0)).valid);
  EXPECT_FALSE(ArcBounds::of(SonarArc{{0, 0}, -1.0, 0.0, 0.1}).valid);
}

TEST(DetectArcIntersection, FastCrossingTestKeepsTheExactCrossings)
{
  // The hand-solved pair above: the upper crossing (3, 4), at acos(7/25) = 73.7 degrees.
  const double up = radToDeg(std::atan2(4.0, 3.0));
  const SonarArc a = arc(0, 0, 5, up), b = arc(6, 0, 5, 180.0 - up);
  Point2 out[2];
  ASSERT_EQ(ArcCrossingTest().crossings(a, ArcBounds::of(a), b, ArcBounds::of(b), out), 1);
  EXPECT_NEAR(out[0].x, 3.0, 1e-12);
  EXPECT_NEAR(out[0].y, 4.0, 1e-12);
  // theta_t 70 degrees keeps it, 75 degrees does not.
  const ArcBounds boundsA = ArcBounds::of(a), boundsB = ArcBounds::of(b);
  EXPECT_EQ(ArcCrossingTest(degToRad(70.0)).crossings(a, boundsA, b, boundsB, out), 1);
  EXPECT_EQ(ArcCrossingTest(degToRad(75.0)).crossings(a, boundsA, b, boundsB, out), 0);
  // Default (not worked out) bounds: the same answer the exact way.
  EXPECT_EQ(ArcCrossingTest().crossings(a, ArcBounds{}, b, ArcBounds{}, out), 1);
  EXPECT_NEAR(out[0].y, 4.0, 1e-12);
}

TEST(DetectArcIntersection, FastCrossingTestMatchesIntersectArcsBitForBit)
{
  // Random pairs, and pairs built to sit on the boundaries where rounding could decide: a
  // crossing exactly on an arc's edge, a crossing angle exactly theta_t, touching and nested
  // circles, near-concentric centres, arcs across the pi seam, apertures 0 to 360 degrees.
  std::mt19937 random(20260516);
  std::uniform_real_distribution<double> coordinate(-3.0, 3.0), radius(0.05, 5.0),
      angle(-kPi, kPi), unit(0.0, 1.0);
  const double halves[] = {0.0, degToRad(7.5), degToRad(11.25), degToRad(45.0), kPi / 2, kPi};
  const std::optional<double> minAngles[] = {std::nullopt, degToRad(20.0), 0.0, kPi / 2};
  const auto randomArc = [&] {
    return SonarArc{{coordinate(random), coordinate(random)}, radius(random), angle(random),
                    halves[random() % 6]};
  };
  std::size_t pairs = 0, withCrossings = 0;
  for (int k = 0; k < 20000; ++k)
  {
    SonarArc a = randomArc(), b = randomArc();
    switch (k % 6)
    {
      case 1:  // b's circle through the end of a's arc
      {
        const Point2 end = a.pointAt(a.axis + (k % 12 < 6 ? 1 : -1) * a.halfAperture);
        b.radius = std::hypot(end.x - b.centre.x, end.y - b.centre.y);
        b.axis = std::atan2(end.y - b.centre.y, end.x - b.centre.x);
        break;
      }
      case 2:  // a crossing angle of exactly 20 degrees (law of cosines)
      {
        const double d = std::hypot(b.centre.x - a.centre.x, b.centre.y - a.centre.y);
        const double r1 = 0.6 * d, c = std::cos(degToRad(20.0));
        // r2 solves d^2 = r1^2 + r2^2 - 2 r1 r2 c (the positive root)
        b.radius = r1 * c + std::sqrt(std::max(0.0, d * d - r1 * r1 * (1 - c * c)));
        a.radius = r1;
        a.axis = std::atan2(b.centre.y - a.centre.y, b.centre.x - a.centre.x);
        b.axis = a.axis + kPi;
        a.halfAperture = b.halfAperture = kPi;
        break;
      }
      case 3:  // touching, externally or internally
      {
        const double d = std::hypot(b.centre.x - a.centre.x, b.centre.y - a.centre.y);
        if (k % 12 < 6) b.radius = d - a.radius > 0 ? d - a.radius : a.radius - d;
        else b.radius = a.radius + d;
        break;
      }
      case 4:  // near-concentric
        b.centre = {a.centre.x + 1e-9 * (1 + unit(random)) * (k % 2 ? 1 : 100),
                    a.centre.y - 1e-9 * unit(random)};
        b.radius = a.radius * (1 + 1e-12 * unit(random));
        break;
      case 5:  // one transducer's successive readings: a few cm apart, similar ranges
        b.centre = {a.centre.x + 0.05 * unit(random), a.centre.y + 0.05 * unit(random)};
        b.radius = a.radius + 0.02 * (unit(random) - 0.5);
        b.axis = a.axis + 0.05 * (unit(random) - 0.5);
        b.halfAperture = a.halfAperture;
        break;
      default:
        break;
    }
    for (const auto& minAngle : minAngles)
    {
      ASSERT_TRUE(sameCrossings(a, b, minAngle)) << "pair " << k;
      ASSERT_TRUE(sameCrossings(b, a, minAngle)) << "pair " << k << " swapped";
      ++pairs;
      if (!referenceCrossings(a, b, minAngle).empty()) ++withCrossings;
    }
  }
  // The cases are not all trivial rejections.
  EXPECT_GT(withCrossings, pairs / 20);
}
