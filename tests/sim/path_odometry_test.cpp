// The robot's true path and its odometry error model, against hand-computed motion.
#include <sonarslam/core/angle.h>
#include <sonarslam/sim/odometry_model.h>
#include <sonarslam/sim/waypoint_path.h>

#include <gtest/gtest.h>

namespace sonarslam::sim
{
namespace
{
PathOptions squareLoop()
{
  PathOptions path;
  path.start = {0, 0, 0};
  path.waypoints = {{2, 0}, {2, 2}, {0, 2}, {0, 0}};
  path.laps = 2;
  path.speed = 0.5;
  path.turnRateDeg = 45;
  path.finalHeading = 0.0;
  return path;
}
}  // namespace

TEST(SimWaypointPath, DrivesStraightLegsAndTurnsInPlaceAtTheSetRates)
{
  const WaypointPath path(squareLoop());
  // 2 laps x 8 m at 0.5 m/s = 32 s; 8 left turns of 90 deg (3 + 4 + the final one back to
  // heading 0; the first leg needs none) at 45 deg/s = 16 s.
  EXPECT_NEAR(path.length(), 16.0, 1e-12);
  EXPECT_NEAR(path.duration(), 32.0 + 16.0, 1e-9);
  // After 4 s the robot is at the first waypoint, facing +x; 1 s later it has turned 45 deg.
  const Pose2 atFirst = path.poseAt(4.0);
  EXPECT_NEAR(atFirst.x, 2.0, 1e-12);
  EXPECT_NEAR(atFirst.y, 0.0, 1e-12);
  EXPECT_NEAR(path.poseAt(5.0).phi, degToRad(45), 1e-12);
  EXPECT_NEAR(path.poseAt(5.0).x, 2.0, 1e-12);
  // It ends where it started, facing the start heading.
  const Pose2 end = path.poseAt(path.duration() + 1.0);
  EXPECT_NEAR(end.x, 0.0, 1e-9);
  EXPECT_NEAR(end.y, 0.0, 1e-9);
  EXPECT_NEAR(end.phi, 0.0, 1e-12);
  EXPECT_NEAR(path.progressAt(path.duration()).rotation, degToRad(8 * 90.0), 1e-9);
}

TEST(SimOdometry, PerfectlyCalibratedNoiselessOdometryFollowsTheTruth)
{
  const WaypointPath path(squareLoop());
  OdometryModel odometry(OdometryOptions{}, path.poseAt(0));
  Rng rng(1);
  Progress previous;
  // Legs (4 s) and turns (2 s) last whole numbers of 0.1 s steps, so each step is a pure turn
  // or a pure straight piece and the integration is exact up to rounding.
  for (int i = 1; i <= 500; ++i)
  {
    const double t = 0.1 * i;
    const Progress now = path.progressAt(t);
    odometry.advance(now.distance - previous.distance, now.rotation - previous.rotation, rng);
    previous = now;
    const Pose2 truth = path.poseAt(t);
    ASSERT_NEAR(odometry.pose().x, truth.x, 1e-9) << t;
    ASSERT_NEAR(odometry.pose().y, truth.y, 1e-9) << t;
    ASSERT_NEAR(angleDifference(odometry.pose().phi, truth.phi), 0.0, 1e-9) << t;
  }
}

TEST(SimOdometry, WheelbaseErrorScalesEveryTurn)
{
  // A true wheelbase 1 % longer than the nominal one: each wheel rolls 1 % further in a turn,
  // which the nominal wheelbase reads as a turn 1 % too large.
  OdometryOptions options;
  options.wheelbaseScale = 1.01;
  OdometryModel odometry(options, {0, 0, 0});
  Rng rng(1);
  odometry.advance(0.0, degToRad(90), rng);
  EXPECT_NEAR(odometry.pose().phi, degToRad(90.9), 1e-12);
  EXPECT_NEAR(odometry.pose().x, 0.0, 1e-12);
}

TEST(SimOdometry, UnequalWheelRadiiBendAStraightRun)
{
  // The right wheel truly 0.1 % smaller: over 1 m the right encoder reads 1 / 0.999 m and the
  // left 1 m, a heading change of (1 / 0.999 - 1) / 0.4 rad.
  OdometryOptions options;
  options.rightWheelScale = 0.999;
  OdometryModel odometry(options, {0, 0, 0});
  Rng rng(1);
  odometry.advance(1.0, 0.0, rng);
  EXPECT_NEAR(odometry.pose().phi, (1.0 / 0.999 - 1.0) / 0.4, 1e-12);
}

}  // namespace sonarslam::sim
