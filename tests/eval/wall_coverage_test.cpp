// Wall coverage on hand-computed cases: a 10 m wall along the x axis, (0,0) -> (10,0), whose
// reflecting side (the left of from -> to) is y > 0.

#include <sonarslam/core/angle.h>
#include <sonarslam/eval/wall_coverage.h>

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

using namespace sonarslam;
using namespace sonarslam::eval;

namespace
{
const TrueFace kWall{Point2(0, 0), Point2(10, 0)};

/// Poses every 0.1 m from x0 to x1 at height y, all with heading phi.
std::vector<Pose2> drive(double x0, double x1, double y, double phi = 0)
{
  std::vector<Pose2> path;
  const int n = int(std::lround(std::abs(x1 - x0) / 0.1));
  for (int k = 0; k <= n; ++k) path.emplace_back(x0 + (x1 - x0) * k / n, y, phi);
  return path;
}

/// The robot 1 m in front of the wall, from x = 1 to x = 9 (8 m).
std::vector<Pose2> alongTheWall() { return drive(1, 9, 1); }

MapLine lineOnTheWall(double rho = 0, double alpha = kPi / 2)
{
  const double y = rho / std::sin(alpha);  // a horizontal line (alpha = +-pi/2)
  return {rho, alpha, Point2(0, y), Point2(10, y), 7};
}

/// The line through the wall's midpoint (5, 0) rotated by `deg` from the wall.
MapLine rotatedLine(double deg)
{
  const double alpha = kPi / 2 + degToRad(deg);
  const double rho = 5 * std::cos(alpha);
  const Point2 dir(-std::sin(alpha), std::cos(alpha));
  return {rho, alpha, Point2(5 - 5 * dir.x, 0 - 5 * dir.y), Point2(5 + 5 * dir.x, 5 * dir.y), 3};
}
}  // namespace

// Driven along exactly where the robot is abreast of the wall: x in [1, 9], 8 m (the
// definition does not grow the stretch by the 2 m reach at its ends).
TEST(WallCoverage, EightMetresDrivenAlongATenMetreWallIsOneEightMetreStretch)
{
  const WallCoverage c = wallCoverage({kWall}, alongTheWall(), {});
  ASSERT_EQ(c.stretches.size(), 1u);
  const WallStretch& s = c.stretches[0];
  EXPECT_EQ(s.face, 0u);
  EXPECT_NEAR(s.length, 8.0, 1e-9);
  EXPECT_NEAR(s.from.x, 1.0, 1e-9);
  EXPECT_NEAR(s.to.x, 9.0, 1e-9);
  EXPECT_NEAR(s.from.y, 0.0, 1e-12);
  EXPECT_FALSE(s.mapped);
  EXPECT_EQ(s.mapLine, -1);
  EXPECT_EQ(c.mapped, 0u);
  EXPECT_DOUBLE_EQ(c.mappedFraction, 0.0);
  EXPECT_NEAR(c.length, 8.0, 1e-9);
}

TEST(WallCoverage, DrivingTheOtherWayAlongTheWallCountsToo)
{
  const WallCoverage c = wallCoverage({kWall}, drive(9, 1, 1, kPi), {});
  ASSERT_EQ(c.stretches.size(), 1u);
  EXPECT_NEAR(c.stretches[0].length, 8.0, 1e-9);
}

TEST(WallCoverage, HeadingGateIsTwentyDegreesFromParallel)
{
  EXPECT_EQ(wallCoverage({kWall}, drive(1, 9, 1, degToRad(19)), {}).stretches.size(), 1u);
  EXPECT_EQ(wallCoverage({kWall}, drive(1, 9, 1, kPi - degToRad(19)), {}).stretches.size(), 1u);
  EXPECT_TRUE(wallCoverage({kWall}, drive(1, 9, 1, degToRad(21)), {}).stretches.empty());
}

TEST(WallCoverage, DistanceGateIsTwoMetres)
{
  EXPECT_EQ(wallCoverage({kWall}, drive(1, 9, 1.99), {}).stretches.size(), 1u);
  EXPECT_TRUE(wallCoverage({kWall}, drive(1, 9, 2.01), {}).stretches.empty());
}

TEST(WallCoverage, PartsShorterThanThreeMetresAreNoStretch)
{
  EXPECT_TRUE(wallCoverage({kWall}, drive(1, 3.9, 1), {}).stretches.empty());
  const WallCoverage c = wallCoverage({kWall}, drive(1, 4, 1), {});
  ASSERT_EQ(c.stretches.size(), 1u);
  EXPECT_NEAR(c.stretches[0].length, 3.0, 1e-9);
}

TEST(WallCoverage, AStretchIsClippedToItsFace)
{
  const WallCoverage c = wallCoverage({kWall}, drive(-3, 13, 1), {});
  ASSERT_EQ(c.stretches.size(), 1u);
  EXPECT_NEAR(c.stretches[0].length, 10.0, 1e-9);
}

TEST(WallCoverage, MovingAwayFromTheWallSplitsTheStretch)
{
  std::vector<Pose2> path = drive(0, 4, 1);
  for (const Pose2& p : drive(4.1, 5.9, 3)) path.push_back(p);  // 3 m away: not along
  for (const Pose2& p : drive(6, 10, 1)) path.push_back(p);
  const WallCoverage c = wallCoverage({kWall}, path, {});
  ASSERT_EQ(c.stretches.size(), 2u);
  EXPECT_NEAR(c.stretches[0].from.x, 0.0, 1e-9);
  EXPECT_NEAR(c.stretches[0].to.x, 4.0, 1e-9);
  EXPECT_NEAR(c.stretches[1].from.x, 6.0, 1e-9);
  EXPECT_NEAR(c.stretches[1].to.x, 10.0, 1e-9);
}

TEST(WallCoverage, MapLineOnTheWallMapsTheStretch)
{
  const WallCoverage c = wallCoverage({kWall}, alongTheWall(), {lineOnTheWall()});
  ASSERT_EQ(c.stretches.size(), 1u);
  EXPECT_TRUE(c.stretches[0].mapped);
  EXPECT_EQ(c.stretches[0].mapLine, 0);
  EXPECT_EQ(c.stretches[0].mapLineId, 7);
  EXPECT_DOUBLE_EQ(c.stretches[0].overlapFraction, 1.0);
  EXPECT_EQ(c.mapped, 1u);
  EXPECT_DOUBLE_EQ(c.mappedFraction, 1.0);
  EXPECT_NEAR(c.mappedLength, 8.0, 1e-9);
}

TEST(WallCoverage, TheLineNormalsSignDoesNotMatter)
{
  // alpha = -pi/2 with rho = 0 is the same line with the other normal.
  EXPECT_TRUE(wallCoverage({kWall}, alongTheWall(), {lineOnTheWall(0, -kPi / 2)}).stretches[0].mapped);
  // rho < 0 likewise: y = 0.1 written as (-0.1, -pi/2).
  EXPECT_TRUE(wallCoverage({kWall}, alongTheWall(), {lineOnTheWall(-0.1, -kPi / 2)}).stretches[0].mapped);
}

TEST(WallCoverage, LineThirtyCentimetresOffIsNotMapped)
{
  const WallCoverage c = wallCoverage({kWall}, alongTheWall(), {lineOnTheWall(0.3)});
  ASSERT_EQ(c.stretches.size(), 1u);
  EXPECT_FALSE(c.stretches[0].mapped);
  EXPECT_EQ(c.stretches[0].mapLine, -1);
  EXPECT_TRUE(wallCoverage({kWall}, alongTheWall(), {lineOnTheWall(0.14)}).stretches[0].mapped);
  EXPECT_FALSE(wallCoverage({kWall}, alongTheWall(), {lineOnTheWall(0.16)}).stretches[0].mapped);
}

TEST(WallCoverage, LineTenDegreesRotatedIsNotMapped)
{
  // Through the stretch's midpoint, so only the angle gate can reject it.
  EXPECT_FALSE(wallCoverage({kWall}, alongTheWall(), {rotatedLine(10)}).stretches[0].mapped);
  EXPECT_FALSE(wallCoverage({kWall}, alongTheWall(), {rotatedLine(-10)}).stretches[0].mapped);
  EXPECT_TRUE(wallCoverage({kWall}, alongTheWall(), {rotatedLine(4.9)}).stretches[0].mapped);
}

TEST(WallCoverage, ExtentMustOverlapHalfTheStretch)
{
  MapLine shortLine = lineOnTheWall();
  shortLine.extentFrom = Point2(-2, 0);
  shortLine.extentTo = Point2(4.9, 0);  // overlaps [1, 4.9] of [1, 9]: 3.9 / 8 < 0.5
  WallCoverage c = wallCoverage({kWall}, alongTheWall(), {shortLine});
  EXPECT_FALSE(c.stretches[0].mapped);
  EXPECT_EQ(c.stretches[0].mapLine, 0);  // the gated line is still reported
  EXPECT_NEAR(c.stretches[0].overlapFraction, 3.9 / 8, 1e-9);
  shortLine.extentTo = Point2(5.1, 0);  // 4.1 / 8
  MapLine farLine = lineOnTheWall(0.3);
  c = wallCoverage({kWall}, alongTheWall(), {farLine, shortLine});
  EXPECT_TRUE(c.stretches[0].mapped);
  EXPECT_EQ(c.stretches[0].mapLine, 1);
}

TEST(WallCoverage, PerpendicularWallIsNoStretch)
{
  // A face across the robot's way at x = 10.5, facing it (its front is x < 10.5): the robot
  // comes within 2 m of it in front, but heading across it.
  const TrueFace across{Point2(10.5, -3), Point2(10.5, 3)};
  const WallCoverage c = wallCoverage({across}, alongTheWall(), {});
  EXPECT_TRUE(c.stretches.empty());
  EXPECT_DOUBLE_EQ(c.mappedFraction, 0.0);
}

TEST(WallCoverage, RobotBehindTheWallIsNoStretch)
{
  EXPECT_TRUE(wallCoverage({kWall}, drive(1, 9, -1), {}).stretches.empty());
  // The same wall listed the other way round faces the robot.
  const TrueFace reversed{kWall.to, kWall.from};
  const WallCoverage c = wallCoverage({reversed}, drive(1, 9, -1), {});
  ASSERT_EQ(c.stretches.size(), 1u);
  EXPECT_NEAR(c.stretches[0].from.x, 9.0, 1e-9);  // in the face's from -> to direction
  EXPECT_NEAR(c.stretches[0].to.x, 1.0, 1e-9);
}

TEST(WallCoverage, CountsAndFractionsOverSeveralFaces)
{
  // A corridor: the wall below (y = 0) and one above (y = 2, listed right to left so that it
  // faces down); the robot in the middle; only the lower wall is mapped.
  const TrueFace upper{Point2(10, 2), Point2(0, 2)};
  const WallCoverage c = wallCoverage({kWall, upper}, alongTheWall(), {lineOnTheWall()});
  ASSERT_EQ(c.stretches.size(), 2u);
  EXPECT_EQ(c.stretches[0].face, 0u);
  EXPECT_EQ(c.stretches[1].face, 1u);
  EXPECT_TRUE(c.stretches[0].mapped);
  EXPECT_FALSE(c.stretches[1].mapped);
  EXPECT_EQ(c.mapped, 1u);
  EXPECT_DOUBLE_EQ(c.mappedFraction, 0.5);
  EXPECT_NEAR(c.length, 16.0, 1e-9);
  EXPECT_NEAR(c.mappedLength, 8.0, 1e-9);
}

TEST(WallCoverage, RejectsBadOptions)
{
  WallCoverageOptions o;
  o.minLength = 0;
  EXPECT_THROW(wallCoverage({kWall}, alongTheWall(), {}, o), std::invalid_argument);
  o = {};
  o.minOverlapFraction = 1.5;
  EXPECT_THROW(wallCoverage({kWall}, alongTheWall(), {}, o), std::invalid_argument);
}

TEST(EvalLineExtentAgreement, CountsTheExtentPastTheFaceAndFacesMappedTwice)
{
  // A desk face 1.6 m long, (2, 0) -> (3.6, 0), mapped by a line from x = 1.5 to 4.2: 2.7 m of
  // extent, of which 0.5 + 0.6 = 1.1 m lie on no face. A second line 0.05 m off, from x = 3 to
  // 3.5, also lies on it: the face is mapped twice. A third line at y = 1 (1 m from every
  // face) is off every face over all of its 1 m. The sums: 2.7 + 0.5 + 1 = 4.2 m of extent,
  // 1.1 + 0 + 1 = 2.1 m off faces, the whole measured to the 1 cm sampling.
  const std::vector<TrueFace> faces{{Point2(2, 0), Point2(3.6, 0)}};
  const std::vector<MapLine> lines{{0.0, kPi / 2, Point2(1.5, 0), Point2(4.2, 0), 1},
                                   {0.05, kPi / 2, Point2(3, 0.05), Point2(3.5, 0.05), 2},
                                   {1.0, kPi / 2, Point2(2, 1), Point2(3, 1), 3}};
  const LineExtentAgreement a = lineExtentAgreement(faces, lines);
  EXPECT_EQ(a.lines, 3u);
  EXPECT_NEAR(a.extentLength, 4.2, 1e-9);
  EXPECT_NEAR(a.offFaces, 2.1, 0.011);
  EXPECT_EQ(a.facesMapped, 1u);
  EXPECT_EQ(a.facesMappedSeveralTimes, 1u);
  // A line across the face (normal 90 degrees off) is on no face though it crosses it.
  const LineExtentAgreement across =
      lineExtentAgreement(faces, {{2.5, 0.0, Point2(2.5, -0.5), Point2(2.5, 0.5), 4}});
  EXPECT_NEAR(across.offFaces, 1.0, 1e-9);
  EXPECT_EQ(across.facesMapped, 0u);
  LineExtentOptions bad;
  bad.offsetGate = 0;
  EXPECT_THROW(lineExtentAgreement(faces, lines, bad), std::invalid_argument);
}

namespace
{
/// A right-hand side sonar's readings of kWall from the robot driving along y = 1 (heading 0,
/// the beam's axis -90 degrees): transducers at (x, 1) for x from x0 to x1 every 0.5 m, each
/// reading `range` with sigma 1 cm, of landmark `id`.
std::vector<TrueFrameReading> sideReadings(int id, double x0, double x1, double range, double axis = -kPi / 2)
{
  std::vector<TrueFrameReading> out;
  for (double x = x0; x <= x1 + 1e-9; x += 0.5) out.push_back({id, Point2(x, 1), axis, range, 0.01});
  return out;
}
}  // namespace

// The goal as stated ("a line landmark"), checked with the truth: the landmark whose
// readings, placed at the true poses, are echoes of the stretch. The wall was mapped while the
// robot believed itself 0.3 m farther from it, so its map line lies 0.3 m off the face in the
// map frame: wallCoverage's 0.15 m offset gate refuses it, but its readings (1 m from the
// true transducers to the face, 1.00 +- 0.01 read) are the face's, their feet x = 1..6 span
// 5 m of the 8 m stretch [1, 9] (0.625 >= 0.5).
TEST(WallCoverageByReadings, AWallMappedOffByThePoseErrorIsStillItsLandmark)
{
  const std::vector<TrueFrameReading> readings = sideReadings(7, 1, 6, 1.0);
  EXPECT_FALSE(wallCoverage({kWall}, alongTheWall(), {lineOnTheWall(0.3)}).stretches[0].mapped);
  const WallCoverage c = wallCoverageByReadings({kWall}, alongTheWall(), readings);
  ASSERT_EQ(c.stretches.size(), 1u);
  EXPECT_TRUE(c.stretches[0].mapped);
  EXPECT_EQ(c.stretches[0].mapLineId, 7);
  EXPECT_EQ(c.stretches[0].mapLine, -1);
  EXPECT_NEAR(c.stretches[0].overlapFraction, 5.0 / 8, 1e-9);
  EXPECT_EQ(c.mapped, 1u);
  EXPECT_NEAR(c.mappedLength, 8.0, 1e-9);
}

// The feet of one landmark must span half the stretch: x = 1..4.5 is 3.5 / 8 (not mapped);
// two landmarks that together cover it do not add up (the wall is two landmarks, neither
// covers half), the longer one is reported.
TEST(WallCoverageByReadings, OneLandmarksFeetMustSpanHalfTheStretch)
{
  WallCoverage c = wallCoverageByReadings({kWall}, alongTheWall(), sideReadings(3, 1, 4.5, 1.0));
  EXPECT_FALSE(c.stretches[0].mapped);
  EXPECT_NEAR(c.stretches[0].overlapFraction, 3.5 / 8, 1e-9);
  auto two = sideReadings(3, 1, 4.5, 1.0);
  for (const auto& r : sideReadings(4, 5, 8, 1.0)) two.push_back(r);  // 3 / 8
  c = wallCoverageByReadings({kWall}, alongTheWall(), two);
  EXPECT_FALSE(c.stretches[0].mapped);
  EXPECT_EQ(c.stretches[0].mapLineId, 3);
  // x = 1..5: 4 / 8, exactly half.
  c = wallCoverageByReadings({kWall}, alongTheWall(), sideReadings(3, 1, 5, 1.0));
  EXPECT_TRUE(c.stretches[0].mapped);
}

// What is not an echo of the face: a range 2.6 sigma off the 1 m (1.026 against the gate's
// 2.5758 x 0.01), a beam turned away from the wall (axis +90 degrees), a beam 30 degrees off the
// normal (beyond the 27.5 degree lobe), and a reading from behind the face (y = -1). 25.7 mm off
// is still an echo.
TEST(WallCoverageByReadings, OnlyEchoesOfTheFaceCount)
{
  const auto mapped = [](const std::vector<TrueFrameReading>& r) {
    return wallCoverageByReadings({kWall}, alongTheWall(), r).stretches[0].mapped;
  };
  EXPECT_FALSE(mapped(sideReadings(1, 1, 9, 1.026)));
  EXPECT_TRUE(mapped(sideReadings(1, 1, 9, 1.0257)));
  EXPECT_TRUE(mapped(sideReadings(1, 1, 9, 0.9743)));
  EXPECT_FALSE(mapped(sideReadings(1, 1, 9, 1.0, kPi / 2)));
  EXPECT_FALSE(mapped(sideReadings(1, 1, 9, 1.0, -kPi / 2 + degToRad(30))));
  EXPECT_TRUE(mapped(sideReadings(1, 1, 9, 1.0, -kPi / 2 + degToRad(25))));
  auto behind = sideReadings(1, 1, 9, 1.0, kPi / 2);
  for (auto& r : behind) r.transducer.y = -1;
  EXPECT_FALSE(mapped(behind));
}

// A reading is the echo of the face its range fits: with a second wall 0.5 m in front of kWall
// (y = 0.5, facing +y, x = 0..10) takes readings of 0.5 m; readings of 1 m stay kWall's.
TEST(WallCoverageByReadings, EachReadingIsTheEchoOfTheFaceItsRangeFits)
{
  const TrueFace front{Point2(0, 0.5), Point2(10, 0.5)};
  const std::vector<Pose2> path = drive(1, 9, 1);
  WallCoverage c = wallCoverageByReadings({kWall, front}, path, sideReadings(5, 1, 9, 0.5));
  ASSERT_EQ(c.stretches.size(), 2u);
  EXPECT_FALSE(c.stretches[0].mapped);  // kWall
  EXPECT_TRUE(c.stretches[1].mapped);   // front
  c = wallCoverageByReadings({kWall, front}, path, sideReadings(5, 1, 9, 1.0));
  EXPECT_TRUE(c.stretches[0].mapped);
  EXPECT_FALSE(c.stretches[1].mapped);
}

TEST(WallCoverageByReadings, RejectsBadOptions)
{
  ReadingCoverageOptions o;
  o.wallLobeDeg = 90;
  EXPECT_THROW(wallCoverageByReadings({kWall}, alongTheWall(), {}, o), std::invalid_argument);
  o = {};
  o.rangeGateSigmas = 0;
  EXPECT_THROW(wallCoverageByReadings({kWall}, alongTheWall(), {}, o), std::invalid_argument);
  o = {};
  o.stretches.minOverlapFraction = 0;
  EXPECT_THROW(wallCoverageByReadings({kWall}, alongTheWall(), {}, o), std::invalid_argument);
}
