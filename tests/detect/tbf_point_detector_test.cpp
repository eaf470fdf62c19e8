// The TBF point detector on noise-free hand-built runs: exact reflector positions, and each of
// the paper's three improvements doing what it is for (and nothing when switched off).
#include <gtest/gtest.h>
#include <sonarslam/core/angle.h>
#include "detect/point_estimate.h"
#include <sonarslam/detect/tbf_point_detector.h>

#include <Eigen/Dense>
#include <cmath>

#include "synthetic_scans.h"

using namespace sonarslam;
using namespace sonarslam::detect;
using sonarslam::detect::synthetic::pointEchoScan;
using sonarslam::detect::synthetic::uniformRing;
using sonarslam::detect::synthetic::wallEchoScan;

namespace
{
Point2 toWorld(const Pose2& robot, const Point2& local)
{
  const Pose2 p = compose(robot, Pose2(local.x, local.y, 0));
  return {p.x, p.y};
}

/// Drives 0.1 m steps along x to (1, 0), then turns in place 5 degrees per step; returns, for
/// each turning step, whether a point feature was found.
std::vector<bool> driveThenTurnPastAPole(const TbfOptions& tbf)
{
  const auto ring = uniformRing();
  const Point2 pole{1.8, 1.0};
  WallRejectionOptions noRejection;
  noRejection.enabled = false;
  TbfPointDetector detector(tbf, noRejection);
  std::size_t step = 0;
  for (int k = 0; k <= 10; ++k)
  {
    const Pose2 robot(0.1 * k, 0, 0);
    detector.process(robot, pointEchoScan(ring, robot, pole), step++);
  }
  std::vector<bool> found;
  for (int k = 1; k <= 60; ++k)
  {
    const Pose2 robot(1.0, 0, degToRad(5.0 * k));
    found.push_back(!detector.process(robot, pointEchoScan(ring, robot, pole), step++).empty());
  }
  return found;
}
}  // namespace

TEST(DetectTbf, ExactRangesGiveTheReflectorItself)
{
  // Every arc passes through the reflector, so every agreeing intersection is the reflector
  // and so is their average (and the least-squares point): exact up to rounding.
  const auto ring = uniformRing();
  const Point2 reflector{2.0, 1.0};
  for (auto method : {PointEstimateMethod::Average, PointEstimateMethod::LeastSquares})
  {
    TbfOptions tbf;
    tbf.estimate = method;
    // Exact crossings are exact however shallow; taking them all makes every step count.
    tbf.stableIntersections = false;
    TbfPointDetector detector(tbf, WallRejectionOptions{});
    int stepsWithFeature = 0;
    for (int k = 0; k < 30; ++k)
    {
      const Pose2 robot(0.05 * k, 0.0, degToRad(2.0 * k));
      const auto points = detector.process(robot, pointEchoScan(ring, robot, reflector), k);
      if (!points.empty()) ++stepsWithFeature;
      for (const auto& p : points)
      {
        const Point2 world = toWorld(robot, p.position);
        EXPECT_NEAR(world.x, reflector.x, 1e-6);
        EXPECT_NEAR(world.y, reflector.y, 1e-6);
        EXPECT_GE(p.supportingIntersections, static_cast<std::size_t>(tbf.minIntersections));
        // The covariance is at least the floor and symmetric positive definite.
        EXPECT_GE(p.covariance(0, 0), tbf.positionStdFloor * tbf.positionStdFloor - 1e-12);
        EXPECT_NEAR(p.covariance(0, 1), p.covariance(1, 0), 1e-12);
        EXPECT_GT(p.covariance.determinant(), 0.0);
      }
    }
    // Without the stability test every scan after the window holds three arcs that saw the
    // reflector finds it.
    EXPECT_GE(stepsWithFeature, 20);
  }
}

TEST(DetectTbf, StableIntersectionsRejectShallowCrossings)
{
  // A reflector 3 m ahead seen from two positions 5 cm apart sideways: the arcs cross at
  // about atan(0.05 / 3) = 1 degree, far below theta_t = 15 degrees.
  const auto ring = uniformRing();
  const Point2 reflector{3.2, 0.0};
  TbfOptions tbf;
  tbf.minIntersections = 1;
  tbf.minDisplacement = 0.01;
  for (bool stable : {true, false})
  {
    tbf.stableIntersections = stable;
    TbfPointDetector detector(tbf, WallRejectionOptions{});
    const Pose2 first(0, 0, 0), second(0, 0.05, 0);
    EXPECT_TRUE(detector.process(first, pointEchoScan(ring, first, reflector)).empty());
    const auto points = detector.process(second, pointEchoScan(ring, second, reflector));
    EXPECT_EQ(points.size(), stable ? 0u : 1u) << "stable_intersections = " << stable;
  }
}

TEST(DetectTbf, RobotDisplacementWindowKeepsFindingFeaturesWhileTurningInPlace)
{
  // The pole is 1.3 m from the turning point; seen from x = 0.1 .. 0.4 m its bearing differs
  // by 21 .. 11.5 degrees from the one at the turning point: with theta_t = 10 degrees the
  // scans from there give stable crossings with every turning scan.
  TbfOptions tbf;
  tbf.thetaT = degToRad(10.0);
  tbf.windowUpdate = WindowUpdateRule::RobotDisplacement;
  const auto robotRule = driveThenTurnPastAPole(tbf);
  tbf.windowUpdate = WindowUpdateRule::SensorDisplacement;
  const auto sensorRule = driveThenTurnPastAPole(tbf);
  // After 30 turning steps (150 degrees) the sensor rule has appended ~10 scans taken from
  // (1, 0) alone (a transducer moves 2 * 0.2 * sin(2.5 deg) = 1.7 cm per step, d_t = 5 cm,
  // window of 10): only arcs from one position remain, their crossings are shallow, nothing
  // is found. The robot rule still holds the scans from x = 0.1 .. 1 m.
  int robotFound = 0, sensorFound = 0;
  for (std::size_t k = 30; k < robotRule.size(); ++k)
  {
    robotFound += robotRule[k];
    sensorFound += sensorRule[k];
  }
  EXPECT_EQ(sensorFound, 0);
  EXPECT_GE(robotFound, 25);  // of 30 steps: the pole stays in view of some beam all along
}

TEST(DetectTbf, WallRejectionRemovesFeaturesOnAPlainWall)
{
  // Driving along a specular wall 1.5 m away: the facing beam and its two neighbours read the
  // wall (lobe 25 degrees > 22.5 degree spacing). Its circles, all tangent to the wall, cross
  // each other just in front of it, so plain TBF reports features on the wall.
  const auto ring = uniformRing();
  TbfOptions tbf;
  tbf.stableIntersections = false;
  for (bool reject : {false, true})
  {
    WallRejectionOptions rejection;
    rejection.enabled = reject;
    TbfPointDetector detector(tbf, rejection);
    int features = 0;
    for (int k = 0; k < 30; ++k)
    {
      const Pose2 robot(0.05 * k, 0, 0);
      features += detector.process(robot, wallEchoScan(ring, robot, 1.5, kPi / 2), k).size();
    }
    if (reject)
      EXPECT_EQ(features, 0);
    else
      EXPECT_GT(features, 10);
  }
}

TEST(DetectTbf, RadialUncertaintyLiesAlongTheLineOfSightOnly)
{
  // A 3-4-5 line of sight: u = (0.6, 0.8), so sigma^2 u u^T = 0.01 [0.36 0.48; 0.48 0.64] is
  // added, and across it (along (-0.8, 0.6)) nothing.
  PositionEstimate estimate;
  estimate.position = {3.0, 4.0};
  estimate.covariance = 1e-4 * Eigen::Matrix2d::Identity();
  addRadialUncertainty(estimate, Point2{0.0, 0.0}, 0.1);
  EXPECT_NEAR(estimate.covariance(0, 0), 1e-4 + 0.0036, 1e-12);
  EXPECT_NEAR(estimate.covariance(0, 1), 0.0048, 1e-12);
  EXPECT_NEAR(estimate.covariance(1, 0), 0.0048, 1e-12);
  EXPECT_NEAR(estimate.covariance(1, 1), 1e-4 + 0.0064, 1e-12);
  const Eigen::Vector2d across(-0.8, 0.6);
  EXPECT_NEAR(across.dot(estimate.covariance * across), 1e-4, 1e-12);
  // No line of sight (the estimate on the viewpoint): nothing to add along.
  PositionEstimate onViewpoint;
  onViewpoint.covariance = Eigen::Matrix2d::Identity();
  addRadialUncertainty(onViewpoint, onViewpoint.position, 0.1);
  EXPECT_EQ(onViewpoint.covariance, Eigen::Matrix2d::Identity());
}

TEST(DetectTbf, ReflectorRadiusStdWidensFeaturesAlongTheSensorsLineOfSight)
{
  // The same noise-free run with and without reflector_radius_std_m: every feature is at the
  // same place, and its covariance differs by exactly sigma^2 u u^T, u the unit direction from
  // the sensor whose reading found it to the feature (robot frame).
  const auto ring = uniformRing();
  const Point2 reflector{2.0, 1.0};
  TbfOptions tight;
  tight.stableIntersections = false;
  tight.reflectorRadiusStd = 0.0;
  TbfOptions wide = tight;
  wide.reflectorRadiusStd = 0.05;
  TbfPointDetector withoutExtent(tight, WallRejectionOptions{});
  TbfPointDetector withExtent(wide, WallRejectionOptions{});
  int compared = 0;
  for (int k = 0; k < 30; ++k)
  {
    const Pose2 robot(0.05 * k, 0.0, degToRad(2.0 * k));
    const auto scan = pointEchoScan(ring, robot, reflector);
    const auto plain = withoutExtent.process(robot, scan, k);
    const auto widened = withExtent.process(robot, scan, k);
    ASSERT_EQ(plain.size(), widened.size());
    for (std::size_t f = 0; f < plain.size(); ++f)
    {
      EXPECT_NEAR(plain[f].position.x, widened[f].position.x, 1e-12);
      EXPECT_NEAR(plain[f].position.y, widened[f].position.y, 1e-12);
      const Pose2& sensor = ring->sensor(widened[f].sensorIndex).onRobot;
      const Eigen::Vector2d u =
          Eigen::Vector2d(widened[f].position.x - sensor.x, widened[f].position.y - sensor.y)
              .normalized();
      const Eigen::Matrix2d added = widened[f].covariance - plain[f].covariance;
      EXPECT_LT((added - 0.05 * 0.05 * u * u.transpose()).norm(), 1e-9);
      ++compared;
    }
  }
  EXPECT_GE(compared, 20);  // as in ExactRangesGiveTheReflectorItself
}
