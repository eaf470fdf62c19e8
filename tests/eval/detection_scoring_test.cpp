// Detection scoring on a hand-built world, every figure computed by hand.
#include <gtest/gtest.h>
#include <sonarslam/core/angle.h>
#include <sonarslam/eval/detection_scoring.h>
#include <sonarslam/sim/world.h>

#include <Eigen/Core>
#include <cmath>
#include <stdexcept>

using namespace sonarslam;
using namespace sonarslam::eval;

namespace
{
/// A 4 m x 4 m room (concave corners at its four vertices) with one pole at (2, 2).
sim::World room()
{
  sim::World world;
  world.addPolyline("room", {{0, 0}, {4, 0}, {4, 4}, {0, 4}}, true);
  world.addPole({"pole", {2, 2}, 0.05});
  return world;
}

/// 16 sonars on a 0.2 m ring, sensor id 0 facing forward; 10.7 m range.
std::shared_ptr<const SonarRing> ring()
{
  std::vector<SonarSensor> sensors;
  for (int i = 0; i < 16; ++i)
  {
    const double h = wrapToPi(2.0 * kPi * i / 16);
    sensors.push_back({i, Pose2(0.2 * std::cos(h), 0.2 * std::sin(h), h)});
  }
  return std::make_shared<const SonarRing>(sensors, degToRad(22.5), 0.15, 10.7);
}

/// Truth at (1, 1) facing +x; odometry far off, to show that scoring uses the truth.
Step stepAt(std::size_t index)
{
  Step step;
  step.index = index;
  step.odometry = Pose2(5, -3, 1.0);
  step.truth = Pose2(1, 1, 0);
  step.scan.ring = ring();
  step.scan.ranges.assign(16, std::nullopt);
  return step;
}

detect::PointFeature point(double x, double y)
{
  detect::PointFeature p;
  p.position = {x, y};
  return p;
}
}  // namespace

TEST(DetectionScoring, PointsPrecisionRmseOnWallAndRecall)
{
  const std::vector<Step> steps{stepAt(0), stepAt(1)};
  std::vector<detect::StepFeatures> features(2);
  features[0].step = 0;
  features[1].step = 1;
  // World positions with the true pose (1, 1, 0): (2.18, 2) is 0.18 m from the pole's centre
  // but 0.13 m from its surface (radius 0.05), where a sonar hears it: correct (a centre-based
  // gate of 0.15 m would call it false);
  // (2, 0.1) is 0.1 m from the wall y = 0 and 2 m from any corner: on a wall; (1.5, 1.5) is
  // neither.
  features[0].points = {point(1.18, 1.0), point(1.0, -0.9), point(0.5, 0.5)};
  features[0].points[0].covariance = Eigen::Vector2d(0.01 * 0.01, 0.02 * 0.02).asDiagonal();
  const DetectionScore score = scoreDetections(features, steps, room());
  EXPECT_EQ(score.point.steps, 2u);
  EXPECT_EQ(score.point.stepsWithFeature, 1u);
  EXPECT_EQ(score.point.count, 3u);
  EXPECT_EQ(score.point.correct, 1u);
  EXPECT_NEAR(score.point.precision, 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(score.point.rmse, 0.13, 1e-12);
  EXPECT_NEAR(score.point.onWallFraction, 1.0 / 3.0, 1e-12);
  // Within 3 m of (1, 1): the corner (0, 0) at 1.41 m and the pole at 1.41 m (the other
  // corners are 3.16 m and more away). The pole was detected, the corner not: recall 1/2.
  EXPECT_EQ(score.point.reflectorsSeen, 2u);
  EXPECT_EQ(score.point.reflectorsDetected, 1u);
  EXPECT_NEAR(score.point.recall, 0.5, 1e-12);
  // NEES of the one correct detection: error (0.13, 0) from the surface point (2.05, 2)
  // against sigma_x = 0.01: 169.
  EXPECT_NEAR(score.point.neesMean, 169.0, 1e-9);
}

TEST(DetectionScoring, LinesAngleOffsetAndEndpointErrors)
{
  const std::vector<Step> steps{stepAt(0)};
  std::vector<detect::StepFeatures> features(1);
  const auto r = ring();
  const std::size_t forward = *r->indexOfId(0);  // the sensor at (0.2, 0) facing +x
  // The wall x = 4 is 3 m ahead of the true pose. A line 4 cm short of it (x = 2.96 in the
  // robot frame), with endpoints 0.5 m either side of the axis: correct.
  detect::LineFeature near;
  near.rho = 2.96;
  near.alpha = 0;
  near.endpointA = {2.96, -0.5};
  near.endpointB = {2.96, 0.5};
  near.middleSensor = forward;
  near.covariance = Eigen::Vector2d(0.02 * 0.02, 0.01 * 0.01).asDiagonal();
  // The same wall seen 10 degrees off: wrong (gate 5 degrees).
  detect::LineFeature turned = near;
  turned.endpointA = {2.96 - 0.5 * std::sin(degToRad(10.0)), -0.5 * std::cos(degToRad(10.0))};
  turned.endpointB = {2.96 + 0.5 * std::sin(degToRad(10.0)), 0.5 * std::cos(degToRad(10.0))};
  features[0].lines = {near, turned};
  const DetectionScore score = scoreDetections(features, steps, room());
  EXPECT_EQ(score.line.count, 2u);
  EXPECT_EQ(score.line.correct, 1u);
  EXPECT_NEAR(score.line.precision, 0.5, 1e-12);
  EXPECT_NEAR(score.line.angleRmseDeg, 0.0, 1e-9);
  EXPECT_NEAR(score.line.offsetRmse, 0.04, 1e-9);
  EXPECT_NEAR(score.line.offsetMean, 0.04, 1e-9);  // in front of the wall: towards the robot
  // Each endpoint's ray from the sensor (1.2, 1) runs 2.76 m in x to the detected endpoint and
  // 2.8 m to the wall, where it is 0.5 * 2.8 / 2.76 off the axis.
  const double expected = std::hypot(0.04, 0.5 * 2.8 / 2.76 - 0.5);
  EXPECT_NEAR(score.line.endpointError, expected, 1e-9);
  // NEES: (rho, alpha) error (2.96 - 3, 0) against sigma_rho = 0.02: 4.
  EXPECT_NEAR(score.line.neesMean, 4.0, 1e-9);
  // The correct line's record (line_errors.csv): the room's second face, (4, 0) -> (4, 4).
  ASSERT_EQ(score.line.errors.size(), 1u);
  const LineErrorRecord& record = score.line.errors[0];
  EXPECT_EQ(record.step, 0u);
  EXPECT_EQ(record.face, 1u);
  EXPECT_EQ(record.faceName, room().walls()[1].name);
  EXPECT_EQ(record.origin, detect::LineOrigin::Triplet);
  EXPECT_NEAR(record.error.x(), -0.04, 1e-9);
  EXPECT_NEAR(record.error.y(), 0.0, 1e-9);
  EXPECT_NEAR((record.covariance - near.covariance).norm(), 0.0, 1e-15);
  EXPECT_NEAR(record.travel, 0.0, 1e-12);
}

TEST(DetectionScoring, LineErrorRecordsCarryTheTrueTravel)
{
  // The robot drives from (1, 1) to (2, 1) and (2, 2) in true poses (its odometry elsewhere):
  // 1 m and then 2 m of true travel. The wall x = 4 seen exactly from the last step, 2 m
  // ahead, is recorded at travel 2 with zero error.
  std::vector<Step> steps{stepAt(0), stepAt(1), stepAt(2)};
  steps[1].truth = Pose2(2, 1, 0);
  steps[2].truth = Pose2(2, 2, 0);
  std::vector<detect::StepFeatures> features(3);
  for (std::size_t k = 0; k < 3; ++k) features[k].step = k;
  detect::LineFeature wall;
  wall.rho = 2.0;
  wall.alpha = 0;
  wall.endpointA = {2.0, -0.5};
  wall.endpointB = {2.0, 0.5};
  wall.covariance = Eigen::Vector2d(1e-4, 1e-4).asDiagonal();
  features[2].lines = {wall};
  const DetectionScore score = scoreDetections(features, steps, room());
  ASSERT_EQ(score.line.errors.size(), 1u);
  EXPECT_EQ(score.line.errors[0].step, 2u);
  EXPECT_NEAR(score.line.errors[0].travel, 2.0, 1e-12);
  EXPECT_NEAR(score.line.errors[0].error.norm(), 0.0, 1e-12);
}

TEST(DetectionScoring, NothingDetectedGivesUndefinedRatios)
{
  const std::vector<Step> steps{stepAt(0)};
  std::vector<detect::StepFeatures> features(1);
  const DetectionScore score = scoreDetections(features, steps, room());
  EXPECT_TRUE(std::isnan(score.point.precision));
  EXPECT_TRUE(std::isnan(score.point.rmse));
  EXPECT_NEAR(score.point.recall, 0.0, 1e-12);  // two reflectors seen, none detected
  EXPECT_TRUE(std::isnan(score.line.precision));
}

TEST(DetectionScoring, StepsWithoutTruthAreAnError)
{
  std::vector<Step> steps{stepAt(0)};
  steps[0].truth.reset();
  std::vector<detect::StepFeatures> features(1);
  features[0].points = {point(1, 0)};
  EXPECT_THROW(scoreDetections(features, steps, room()), std::invalid_argument);
  features[0].step = 7;  // a step the run does not have
  steps[0].truth = Pose2(1, 1, 0);
  EXPECT_THROW(scoreDetections(features, steps, room()), std::invalid_argument);
}
