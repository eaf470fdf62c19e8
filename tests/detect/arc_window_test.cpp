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
/// A window entry of a 16-sonar ring (0.2 m lever arm) at `robot`; arcs do not matter here.
WindowEntry entryAt(const Pose2& robot, std::size_t step)
{
  static const auto ring = synthetic::uniformRing();
  WindowEntry entry;
  entry.step = step;
  entry.robotPose = robot;
  entry.arcs.resize(ring->size());
  for (const auto& s : ring->sensors())
  {
    const Pose2 p = compose(robot, s.onRobot);
    entry.sensorPositions.push_back({p.x, p.y});
  }
  return entry;
}

std::set<std::pair<double, double>> robotPositions(const SlidingArcWindow& window)
{
  std::set<std::pair<double, double>> positions;
  for (const auto& e : window.entries())
    positions.insert({std::round(e.robotPose.x * 1e6), std::round(e.robotPose.y * 1e6)});
  return positions;
}

/// Drive 0.1 m steps along x to (0.2, 0), then turn in place by 10 degrees per step.
void driveThenTurn(SlidingArcWindow& window, int turnSteps)
{
  std::size_t step = 0;
  for (double x : {0.0, 0.1, 0.2}) window.update(entryAt(Pose2(x, 0, 0), step++));
  for (int k = 1; k <= turnSteps; ++k)
    window.update(entryAt(Pose2(0.2, 0, degToRad(10.0 * k)), step++));
}
}  // namespace

TEST(DetectArcWindow, RobotDisplacementRuleKeepsOlderPositionsWhileTurningInPlace)
{
  SlidingArcWindow window(4, WindowUpdateRule::RobotDisplacement, 0.05);
  driveThenTurn(window, 12);
  // The three driving positions stay (0.1 m apart > d'_t); turning replaced the newest entry
  // each time, so it holds the last scan (step 2 + 12 = 14).
  EXPECT_EQ(window.entries().size(), 3u);
  EXPECT_EQ(robotPositions(window).size(), 3u);
  EXPECT_EQ(window.entries().back().step, 14u);
}

TEST(DetectArcWindow, SensorDisplacementRuleFillsUpFromOnePositionWhileTurning)
{
  // A 10 degree turn moves each transducer 2 * 0.2 * sin(5 deg) = 0.035 m < d_t = 0.05; two
  // turns move it 0.069 m > d_t, so every second turning scan is appended: after 12 turns the
  // four entries all come from (0.2, 0), and no baseline is left to triangulate with.
  SlidingArcWindow window(4, WindowUpdateRule::SensorDisplacement, 0.05);
  driveThenTurn(window, 12);
  EXPECT_EQ(window.entries().size(), 4u);
  EXPECT_EQ(robotPositions(window).size(), 1u);
}

TEST(DetectArcWindow, RobotRuleAppendsEveryThresholdDistanceWhenDrivingSlowly)
{
  // 0.015 m per scan and d'_t = 0.05 m: a new entry every 4th scan (0.06 m > 0.05), since
  // replacing the newest entry keeps the position where that entry was first stored.
  SlidingArcWindow window(100, WindowUpdateRule::RobotDisplacement, 0.05);
  int appended = 0;
  for (int k = 0; k < 41; ++k)
    if (window.update(entryAt(Pose2(0.015 * k, 0, 0), k)) == SlidingArcWindow::Update::Appended)
      ++appended;
  EXPECT_EQ(appended, 11);  // scans 0, 4, 8, ..., 40
  EXPECT_EQ(window.entries().size(), 11u);
  EXPECT_EQ(window.entries().back().step, 40u);
}

TEST(DetectArcWindow, SensorRuleDiscardsScansThatDidNotMove)
{
  SlidingArcWindow window(4, WindowUpdateRule::SensorDisplacement, 0.05);
  EXPECT_EQ(window.update(entryAt(Pose2(0, 0, 0), 0)), SlidingArcWindow::Update::Appended);
  EXPECT_EQ(window.update(entryAt(Pose2(0.01, 0, 0), 1)), SlidingArcWindow::Update::Discarded);
  EXPECT_EQ(window.entries().back().step, 0u);
}

TEST(DetectArcWindow, OldestEntryLeavesAFullWindow)
{
  SlidingArcWindow window(2, WindowUpdateRule::RobotDisplacement, 0.05);
  for (int k = 0; k < 5; ++k) window.update(entryAt(Pose2(0.1 * k, 0, 0), k));
  ASSERT_EQ(window.entries().size(), 2u);
  EXPECT_EQ(window.entries().front().step, 3u);
  EXPECT_EQ(window.entries().back().step, 4u);
}
