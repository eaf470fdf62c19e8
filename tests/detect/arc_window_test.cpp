// The two sliding-window update rules (paper equations 2 and 3), under pure rotation and slow
// translation.
#include <gtest/gtest.h>
#include <sonarslam/core/angle.h>
#include <sonarslam/detect/arc_window.h>

#include <cmath>
#include <set>

#include "synthetic_scans.h"

using namespace sonarslam;
using namespace sonarslam::detect;

namespace
{
/// The arc of sensor `sensor` of a 16-sonar ring (0.2 m lever arm) with the robot at `robot`;
/// its radius does not matter here.
WindowArc arcAt(const Pose2& robot, std::size_t step, std::size_t sensor = 0)
{
  static const auto ring = synthetic::uniformRing();
  WindowArc arc;
  arc.step = step;
  arc.sensor = sensor;
  arc.robotPose = robot;
  arc.arc = makeArc(robot, *ring, sensor, 1.0);
  return arc;
}

std::set<std::pair<double, double>> robotPositions(const SlidingArcWindow& window)
{
  std::set<std::pair<double, double>> positions;
  window.forEachArc([&](const WindowArc& a) {
    positions.insert({std::round(a.robotPose.x * 1e6), std::round(a.robotPose.y * 1e6)});
  });
  return positions;
}

/// Drive 0.1 m steps along x to (0.2, 0), then turn in place by 10 degrees per step; sensor 0
/// reads every step.
void driveThenTurn(SlidingArcWindow& window, int turnSteps)
{
  std::size_t step = 0;
  for (double x : {0.0, 0.1, 0.2}) window.update(arcAt(Pose2(x, 0, 0), step++));
  for (int k = 1; k <= turnSteps; ++k)
    window.update(arcAt(Pose2(0.2, 0, degToRad(10.0 * k)), step++));
}
}  // namespace

TEST(DetectArcWindow, RobotDisplacementRuleKeepsOlderPositionsWhileTurningInPlace)
{
  SlidingArcWindow window(4, WindowUpdateRule::RobotDisplacement, 0.05);
  driveThenTurn(window, 12);
  // The three driving positions stay (0.1 m apart > d'_t); turning replaced the newest arc
  // each time, so it holds the last reading (step 2 + 12 = 14).
  EXPECT_EQ(window.size(), 3u);
  EXPECT_EQ(robotPositions(window).size(), 3u);
  EXPECT_EQ(window.arcsOf(0).back().step, 14u);
}

TEST(DetectArcWindow, SensorDisplacementRuleFillsUpFromOnePositionWhileTurning)
{
  // A 10 degree turn moves each transducer 2 * 0.2 * sin(5 deg) = 0.035 m < d_t = 0.05; two
  // turns move it 0.069 m > d_t, so every second turning scan is appended: after 12 turns the
  // four entries all come from (0.2, 0), and no baseline is left to triangulate with.
  SlidingArcWindow window(4, WindowUpdateRule::SensorDisplacement, 0.05);
  driveThenTurn(window, 12);
  EXPECT_EQ(window.size(), 4u);
  EXPECT_EQ(robotPositions(window).size(), 1u);
}

TEST(DetectArcWindow, RobotRuleAppendsEveryThresholdDistanceWhenDrivingSlowly)
{
  // 0.015 m per scan and d'_t = 0.05 m: a new entry every 4th scan (0.06 m > 0.05), since
  // replacing the newest entry keeps the position where that entry was first stored.
  SlidingArcWindow window(100, WindowUpdateRule::RobotDisplacement, 0.05);
  int appended = 0;
  for (int k = 0; k < 41; ++k)
    if (window.update(arcAt(Pose2(0.015 * k, 0, 0), k)) == SlidingArcWindow::Update::Appended)
      ++appended;
  EXPECT_EQ(appended, 11);  // scans 0, 4, 8, ..., 40
  EXPECT_EQ(window.size(), 11u);
  EXPECT_EQ(window.arcsOf(0).back().step, 40u);
}

TEST(DetectArcWindow, SensorRuleDiscardsScansThatDidNotMove)
{
  SlidingArcWindow window(4, WindowUpdateRule::SensorDisplacement, 0.05);
  EXPECT_EQ(window.update(arcAt(Pose2(0, 0, 0), 0)), SlidingArcWindow::Update::Appended);
  EXPECT_EQ(window.update(arcAt(Pose2(0.01, 0, 0), 1)), SlidingArcWindow::Update::Discarded);
  EXPECT_EQ(window.arcsOf(0).back().step, 0u);
}

TEST(DetectArcWindow, OldestEntryLeavesAFullWindow)
{
  SlidingArcWindow window(2, WindowUpdateRule::RobotDisplacement, 0.05);
  for (int k = 0; k < 5; ++k) window.update(arcAt(Pose2(0.1 * k, 0, 0), k));
  ASSERT_EQ(window.size(), 2u);
  EXPECT_EQ(window.arcsOf(0).front().step, 3u);
  EXPECT_EQ(window.arcsOf(0).back().step, 4u);
}

TEST(DetectArcWindow, ReplacingOneSensorsNewestArcKeepsTheOtherSensorsFreshReadings)
{
  // A timed ring brings a few fresh readings per scan. Sensor 0 reads at step 0, sensor 1 at
  // step 1, sensor 0 again at step 2, the robot creeping 0.01 m per step (< d'_t). A window of
  // whole scans would replace scan 0 by scan 1 and scan 1 by scan 2, keeping only the last
  // reading; in one slot, sensor 0's arc is replaced and sensor 1's stays.
  SlidingArcWindow window(4, WindowUpdateRule::RobotDisplacement, 0.05);
  EXPECT_EQ(window.update(arcAt(Pose2(0.00, 0, 0), 0, 0)), SlidingArcWindow::Update::Appended);
  EXPECT_EQ(window.update(arcAt(Pose2(0.01, 0, 0), 1, 1)),
            SlidingArcWindow::Update::ReplacedNewest);  // joins the slot, replaces nothing
  EXPECT_EQ(window.update(arcAt(Pose2(0.02, 0, 0), 2, 0)),
            SlidingArcWindow::Update::ReplacedNewest);
  ASSERT_EQ(window.size(), 2u);
  EXPECT_EQ(window.arcsOf(0).back().step, 2u);
  ASSERT_EQ(window.arcsOf(1).size(), 1u);
  EXPECT_EQ(window.arcsOf(1).back().step, 1u);
}
