// Segment extents of line landmarks: the overlap test that keeps collinear walls apart.

#include <sonarslam/core/angle.h>
#include "slam/line_extent.h"
#include "slam/tentative_landmarks.h"
#include <sonarslam/slam/slam_options.h>

#include <cmath>

#include <gtest/gtest.h>

using namespace sonarslam;
using namespace sonarslam::slam;

namespace
{
/// The gates of a `[slam]` section that sets confirmations = 3 and tentative_max_age_steps = 30
/// (neither auto), the other tentative keys at their defaults.
TentativeGates fixedGates()
{
  SlamOptions options;
  options.confirmations = 3;
  options.tentativeMaxAgeSteps = 30;
  return TentativeGates(options);
}

// The wall y = 3 as a world line: normal (0, 1), rho = 3, alpha = 90 deg. Its direction
// (-sin(alpha), cos(alpha)) = (-1, 0), so coordinates along it are -x.
const Eigen::Vector2d kWall(3.0, M_PI / 2);
}  // namespace

TEST(SlamLineExtent, GapAlongTheLineOfCollinearSegments)
{
  const Segment left{{-1.0, 3.0}, {0.0, 3.0}};
  const Segment right{{4.0, 3.0}, {5.0, 3.0}};
  const Segment middle{{-0.5, 3.02}, {4.5, 2.98}};
  EXPECT_NEAR(gapAlongLine(left, right, kWall), 4.0, 1e-12);    // 0 .. 4 apart
  EXPECT_NEAR(gapAlongLine(left, middle, kWall), -0.5, 1e-12);  // overlapping by 0.5 m
}

TEST(SlamLineExtent, GrownExtentIsTheUnionOnTheLine)
{
  const Segment seen{{0.0, 3.0}, {1.0, 3.0}};
  const Segment next{{0.8, 3.1}, {2.5, 2.9}};  // off the line by 0.1 m: projected onto it
  const Segment grown = grownExtent(seen, next, kWall);
  const double x0 = std::min(grown.a.x(), grown.b.x()), x1 = std::max(grown.a.x(), grown.b.x());
  EXPECT_NEAR(x0, 0.0, 1e-12);
  EXPECT_NEAR(x1, 2.5, 1e-12);
  EXPECT_NEAR(grown.a.y(), 3.0, 1e-12);
  EXPECT_NEAR(grown.b.y(), 3.0, 1e-12);
}

TEST(SlamTentativeLandmarks, ConfirmsAfterTheConfiguredSightingsOnly)
{
  const TentativeGates gates = fixedGates();
  TentativeLandmarks list(gates);
  const Segment none;
  EXPECT_FALSE(list.observe(results::LandmarkType::Point, {1.0, 1.0}, none, 0));
  EXPECT_FALSE(list.observe(results::LandmarkType::Point, {1.05, 1.0}, none, 1));
  // Another point 1 m away is a different candidate, not a confirmation.
  EXPECT_FALSE(list.observe(results::LandmarkType::Point, {2.0, 1.0}, none, 1));
  const auto confirmed = list.observe(results::LandmarkType::Point, {0.97, 1.0}, none, 2);
  ASSERT_TRUE(confirmed.has_value());
  EXPECT_EQ(confirmed->observations, 3);
  EXPECT_NEAR(confirmed->params.x(), (1.0 + 1.05 + 0.97) / 3, 1e-12);  // running mean
  EXPECT_EQ(list.candidates().size(), 1u);                               // the other one is left
  list.expire(2 + std::size_t(gates.maxAgeSteps) + 1);
  EXPECT_TRUE(list.candidates().empty());
}

TEST(SlamTentativeLandmarks, AWallThroughTheOriginConfirmsInEitherWritingOfRho)
{
  // The wall y = 0.02 seen as (rho 0.02, alpha pi/2), then, from a pose estimate 3 cm off, as
  // y = -0.01: a world line from a measurement has rho >= 0, so that is (0.01, -pi/2). Both are
  // one line, (0.01, -pi/2) = (-0.01, pi/2), within the 0.10 m and 5 degree gates: the second
  // sighting confirms the first (confirmations 2), and the candidate's running mean in the
  // first's writing is rho (0.02 - 0.01) / 2 = 0.005 at alpha pi/2.
  TentativeGates gates = fixedGates();
  gates.confirmations = 2;
  TentativeLandmarks list(gates);
  const Segment seen{Eigen::Vector2d(-0.5, 0.0), Eigen::Vector2d(0.5, 0.0)};
  EXPECT_FALSE(list.observe(results::LandmarkType::Line, {0.02, kPi / 2}, seen, 0));
  const auto confirmed = list.observe(results::LandmarkType::Line, {0.01, -kPi / 2}, seen, 1);
  ASSERT_TRUE(confirmed.has_value());
  EXPECT_NEAR(confirmed->params.x(), 0.005, 1e-12);
  EXPECT_NEAR(confirmed->params.y(), kPi / 2, 1e-12);
  EXPECT_TRUE(list.candidates().empty());
}

TEST(SlamTentativeLandmarks, CollinearButDistantWallPiecesStaySeparate)
{
  TentativeGates gates = fixedGates();
  gates.confirmations = 2;
  gates.lineExtentGapM = 0.5;
  TentativeLandmarks list(gates);
  EXPECT_FALSE(list.observe(results::LandmarkType::Line, kWall, {{-1.0, 3.0}, {0.0, 3.0}}, 0));
  // Same (rho, alpha) but 4 m further along the wall: another piece of wall (another room's
  // side of a doorway), so it must not confirm the first.
  EXPECT_FALSE(list.observe(results::LandmarkType::Line, kWall, {{4.0, 3.0}, {5.0, 3.0}}, 1));
  EXPECT_EQ(list.candidates().size(), 2u);
  EXPECT_TRUE(list.observe(results::LandmarkType::Line, kWall, {{0.2, 3.0}, {0.9, 3.0}}, 2).has_value());
}

TEST(SlamTentative, AMotionLineCountsAsTheSightingsOfItsReadings)
{
  // Three confirmations: a wall y = 1 seen as a 6-reading motion line (2 sightings) and then
  // as a triplet line (1) is confirmed by the second sighting, a 9-reading motion line (3) at
  // once; three triplet lines need three sightings, as before.
  using namespace sonarslam::slam;
  const Eigen::Vector2d wall(1.0, 1.5707963267948966);  // y = 1, normal +y
  const Segment piece{Eigen::Vector2d(0, 1), Eigen::Vector2d(0.6, 1)};
  TentativeLandmarks motion(fixedGates());
  EXPECT_FALSE(motion.observe(results::LandmarkType::Line, wall, piece, 0, 2));
  EXPECT_TRUE(motion.observe(results::LandmarkType::Line, wall, piece, 5, 1));
  TentativeLandmarks long_(fixedGates());
  EXPECT_TRUE(long_.observe(results::LandmarkType::Line, wall, piece, 0, 3));
  TentativeLandmarks triplets(fixedGates());
  EXPECT_FALSE(triplets.observe(results::LandmarkType::Line, wall, piece, 0));
  EXPECT_FALSE(triplets.observe(results::LandmarkType::Line, wall, piece, 1));
  EXPECT_TRUE(triplets.observe(results::LandmarkType::Line, wall, piece, 2));
}

TEST(SlamTentativeLandmarks, AutoConfirmationsRule)
{
  // max(2, round(3 q)): three sightings on a ring whose every echo is new at every step, two
  // once fewer than 5/6 of them are (the Udacity log 0.46, the Pioneer 0.2-0.3), never one.
  EXPECT_EQ(autoConfirmations(1.0), 3);
  EXPECT_EQ(autoConfirmations(0.9), 3);
  EXPECT_EQ(autoConfirmations(0.8), 2);
  EXPECT_EQ(autoConfirmations(0.46), 2);
  EXPECT_EQ(autoConfirmations(0.0), 2);
}

TEST(SlamTentativeLandmarks, AutoAgeCountsFullRingLooks)
{
  // tentative_max_age_steps = auto: 30 looks. A ring that fires at once adds one look per step,
  // so a candidate seen at step 0 lives through step 30 and goes at step 31, as the 30 steps of
  // the explicit setting; a ring a third of whose echoes are new per step adds 1/3 per step:
  // it waits 90 steps and goes at step 91.
  for (const double share : {1.0, 1.0 / 3.0})
  {
    TentativeGates gates = fixedGates();
    gates.ageInLooks = true;
    gates.maxAgeSteps = kAutoTentativeMaxAgeLooks;
    TentativeLandmarks list(gates);
    list.advance(share);  // step 0
    ASSERT_FALSE(list.observe(results::LandmarkType::Point, {1.0, 1.0}, Segment{}, 0));
    const int lastKept = int(std::lround(kAutoTentativeMaxAgeLooks / share));
    for (int step = 1; step <= lastKept; ++step)
    {
      list.advance(share);
      list.expire(std::size_t(step));
    }
    EXPECT_EQ(list.candidates().size(), 1u) << "share " << share;
    list.advance(share);
    list.expire(std::size_t(lastKept + 1));
    EXPECT_TRUE(list.candidates().empty()) << "share " << share;
  }
}

TEST(SlamTentativeLandmarks, AutoConfirmationsFollowTheRunsFreshShare)
{
  // confirmations = auto: 3 while every echo is new, 2 once the mean share falls below 5/6.
  TentativeGates gates = fixedGates();
  gates.confirmationsAuto = true;
  TentativeLandmarks list(gates);
  list.advance(1.0);
  EXPECT_EQ(list.gates().confirmations, 3);
  list.advance(0.2);  // mean 0.6
  EXPECT_EQ(list.gates().confirmations, 2);
  ASSERT_FALSE(list.observe(results::LandmarkType::Point, {1.0, 1.0}, Segment{}, 1));
  EXPECT_TRUE(list.observe(results::LandmarkType::Point, {1.0, 1.0}, Segment{}, 2).has_value());
}
