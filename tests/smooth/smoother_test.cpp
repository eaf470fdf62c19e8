#include "hand_made_world.h"

#include <gtest/gtest.h>
#include <sonarslam/core/measurement_models.h>
#include <sonarslam/smooth/smoother.h>

using namespace sonarslam;
using namespace sonarslam::smooth;
using namespace sonarslam::smooth::testing;

namespace
{
SmootherOptions plainLeastSquares()
{
  SmootherOptions options;
  options.loss = RobustLoss::None;
  options.functionTolerance = 1e-14;
  options.gradientTolerance = 1e-14;
  options.parameterTolerance = 1e-14;
  return options;
}

results::Landmark pointLandmark(int id, double x, double y)
{
  results::Landmark l;
  l.id = id;
  l.type = results::LandmarkType::Point;
  l.params = {x, y};
  return l;
}

results::Association pointObservation(std::size_t step, int id, double x, double y, double sigma)
{
  results::Association a;
  a.step = step;
  a.landmarkId = id;
  a.type = results::LandmarkType::Point;
  a.measurement = {x, y};
  a.covariance = Eigen::Matrix2d::Identity() * sigma * sigma;
  return a;
}

/// Two poses on the x axis and one point landmark ahead, every sigma 0.1 m:
///   odometry says pose 1 is at x = 1; pose 0 sees the landmark at x = 2; pose 1 sees it 0.8 ahead.
/// With a = pose 1's x and b = the landmark's x, least squares minimises
///   (a - 1)^2 + (b - 2)^2 + (b - a - 0.8)^2  ->  2a - b = 0.2, 2b - a = 2.8  ->  a = 16/15, b = 29/15,
/// each residual is then 1/15 (in metres), so the cost is 0.5 * 3 * (1/15 / 0.1)^2 = 2/3.
/// The x rows do not involve y or the headings at y = theta = 0, so the information of (a, b)
/// is [[2, -1], [-1, 2]] / 0.1^2 and var(a) = 2/3 * 0.1^2.
SmootherInput twoPoseProblem()
{
  SmootherInput input;
  input.odometry = {{0, 0, 0}, {1, 0, 0}};
  input.initialPoses = {{0, 0, 0}, {1.3, -0.1, 0.05}};  // the EKF's guess, off
  input.odometryNoise.sigmaXyPerM = 0.1;                 // 0.1 m over the 1 m increment
  input.odometryNoise.sigmaThetaPerM = 0.0;
  input.odometryNoise.sigmaThetaPerRad = 0.0;
  input.odometryNoise.sigmaThetaMin = 0.01;
  input.landmarks = {pointLandmark(7, 2.3, 0.2)};
  input.associations = {pointObservation(0, 7, 2.0, 0.0, 0.1), pointObservation(1, 7, 0.8, 0.0, 0.1)};
  return input;
}
}  // namespace

TEST(SmoothSmoother, HandComputedOptimumCostAndCovarianceOfATwoPoseProblem)
{
  const SmootherResult result = smoothRun(twoPoseProblem(), plainLeastSquares());
  ASSERT_TRUE(result.summary.converged) << result.summary.report;
  EXPECT_NEAR(result.poses[1].x, 16.0 / 15.0, 1e-7);
  EXPECT_NEAR(result.poses[1].y, 0.0, 1e-7);
  EXPECT_NEAR(result.poses[1].phi, 0.0, 1e-7);
  EXPECT_NEAR(result.landmarks[0].params[0], 29.0 / 15.0, 1e-7);
  EXPECT_NEAR(result.landmarks[0].params[1], 0.0, 1e-7);
  EXPECT_NEAR(result.summary.finalCost, 2.0 / 3.0, 1e-9);
  EXPECT_GT(result.summary.initialCost, result.summary.finalCost);
  ASSERT_TRUE(result.finalPoseCovariance.has_value());
  EXPECT_NEAR((*result.finalPoseCovariance)(0, 0), 2.0 / 3.0 * 0.01, 1e-9);
  EXPECT_NEAR((*result.finalPoseCovariance)(0, 1), 0.0, 1e-9);
  EXPECT_EQ(result.odometryFactors, 1u);
  EXPECT_EQ(result.pointFactors, 2u);
  EXPECT_EQ(result.landmarks[0].observations, 2);
}

TEST(SmoothSmoother, GaugeKeepsTheFirstPoseWhereTheInitialEstimatePutsIt)
{
  SmootherInput input = twoPoseProblem();
  // Shift everything the EKF says by (5, 5): the relative solution is the same, anchored there.
  for (auto& p : input.initialPoses) p.x += 5, p.y += 5;
  input.landmarks[0].params += Eigen::Vector2d(5, 5);
  const SmootherResult result = smoothRun(input, plainLeastSquares());
  EXPECT_DOUBLE_EQ(result.poses[0].x, 5.0);
  EXPECT_DOUBLE_EQ(result.poses[0].y, 5.0);
  EXPECT_NEAR(result.poses[1].x, 5.0 + 16.0 / 15.0, 1e-7);
  EXPECT_NEAR(result.landmarks[0].params[0], 5.0 + 29.0 / 15.0, 1e-7);
}

// Consistent data (odometry and exact observations of three reflectors and four walls along a
// square loop that closes on itself) has the truth as its optimum with zero cost; starting from
// a drifted trajectory and shifted landmarks the smoother must get there.
TEST(SmoothSmoother, SquareLoopWithConsistentDataConvergesToTheTruth)
{
  const TrueFeatures world = handMadeRoom();
  const std::vector<Pose2> truth = squareLoop();
  SmootherInput input;
  input.odometry = truth;
  for (std::size_t i = 0; i < truth.size(); ++i)  // heading drift of 1 degree per step
  {
    const double drift = degToRad(1.0) * static_cast<double>(i);
    input.initialPoses.push_back({truth[i].x + 0.02 * i, truth[i].y - 0.01 * i, truth[i].phi + drift});
  }
  input.initialPoses[0] = truth[0];
  for (std::size_t i = 0; i < world.pointReflectors.size(); ++i)
    input.landmarks.push_back(pointLandmark(static_cast<int>(i), world.pointReflectors[i].x + 0.2,
                                            world.pointReflectors[i].y - 0.15));
  for (std::size_t w = 0; w < world.walls.size(); ++w)
  {
    results::Landmark line;
    line.id = 100 + static_cast<int>(w);
    line.type = results::LandmarkType::Line;
    line.params = wallInRobotFrame({0, 0, 0}, world.walls[w]) + Eigen::Vector2d(0.1, 0.05);
    input.landmarks.push_back(line);
  }
  input.associations = exactObservations(truth, world);

  SmootherOptions options = plainLeastSquares();
  options.loss = RobustLoss::Huber;  // inliers only: a robust loss must not move the optimum
  const SmootherResult result = smoothRun(input, options);
  ASSERT_TRUE(result.summary.converged) << result.summary.report;
  EXPECT_GT(result.summary.initialCost, 1.0);
  EXPECT_LT(result.summary.finalCost, 1e-12);
  for (std::size_t i = 0; i < truth.size(); ++i)
  {
    EXPECT_NEAR(result.poses[i].x, truth[i].x, 1e-6) << "step " << i;
    EXPECT_NEAR(result.poses[i].y, truth[i].y, 1e-6) << "step " << i;
    EXPECT_NEAR(angleDifference(result.poses[i].phi, truth[i].phi), 0.0, 1e-6) << "step " << i;
  }
  for (std::size_t i = 0; i < world.pointReflectors.size(); ++i)
  {
    EXPECT_NEAR(result.landmarks[i].params[0], world.pointReflectors[i].x, 1e-6);
    EXPECT_NEAR(result.landmarks[i].params[1], world.pointReflectors[i].y, 1e-6);
  }
  for (std::size_t w = 0; w < world.walls.size(); ++w)
  {
    const Eigen::Vector2d expected = wallInRobotFrame({0, 0, 0}, world.walls[w]);
    const results::Landmark& line = result.landmarks[world.pointReflectors.size() + w];
    EXPECT_NEAR(line.params[0], expected[0], 1e-6);
    EXPECT_NEAR(angleDifference(line.params[1], expected[1]), 0.0, 1e-6);
    EXPECT_GE(line.params[0], 0.0) << "lines come back normalised";
  }
}

// One gross outlier (an observation 1 m off, 50 sigma) among exact ones. Least squares
// spreads it over the estimate; the Huber loss grows only linearly beyond 2 sigma, so the
// outlier's pull is bounded and the landmark stays much closer to the truth.
TEST(SmoothSmoother, RobustLossBoundsThePullOfAnOutlier)
{
  SmootherInput input;
  for (int i = 0; i < 5; ++i) input.odometry.push_back({0.5 * i, 0, 0});
  input.initialPoses = input.odometry;
  input.landmarks = {pointLandmark(1, 3.1, 1.1)};
  for (std::size_t step = 0; step < 5; ++step)
    input.associations.push_back(pointObservation(step, 1, 3.0 - 0.5 * step, 1.0, 0.02));
  input.associations[4].measurement += Eigen::Vector2d(1.0, 0.0);  // the outlier

  auto landmarkError = [&](RobustLoss loss) {
    SmootherOptions options;
    options.loss = loss;
    const SmootherResult r = smoothRun(input, options);
    return (r.landmarks[0].params - Eigen::Vector2d(3.0, 1.0)).norm();
  };
  const double leastSquaresError = landmarkError(RobustLoss::None);
  const double huberError = landmarkError(RobustLoss::Huber);
  EXPECT_GT(leastSquaresError, 0.05);
  EXPECT_LT(huberError, leastSquaresError / 3.0);
}

TEST(SmoothSmoother, InconsistentInputIsAClearError)
{
  const SmootherOptions options;
  SmootherInput unknownLandmark = twoPoseProblem();
  unknownLandmark.associations[1].landmarkId = 8;
  EXPECT_THROW(smoothRun(unknownLandmark, options), std::invalid_argument);

  SmootherInput wrongType = twoPoseProblem();
  wrongType.associations[1].type = results::LandmarkType::Line;
  EXPECT_THROW(smoothRun(wrongType, options), std::invalid_argument);

  SmootherInput stepBeyondRun = twoPoseProblem();
  stepBeyondRun.associations[1].step = 2;
  EXPECT_THROW(smoothRun(stepBeyondRun, options), std::invalid_argument);

  SmootherInput badCovariance = twoPoseProblem();
  badCovariance.associations[0].covariance << 1, 2, 2, 1;
  EXPECT_THROW(smoothRun(badCovariance, options), std::invalid_argument);

  SmootherInput sizes = twoPoseProblem();
  sizes.odometry.pop_back();
  EXPECT_THROW(smoothRun(sizes, options), std::invalid_argument);
}

TEST(SmoothSmoother, UnobservedLandmarksAreKeptUnchanged)
{
  SmootherInput input = twoPoseProblem();
  input.landmarks.push_back(pointLandmark(9, -4.0, 2.0));
  const SmootherResult result = smoothRun(input, plainLeastSquares());
  EXPECT_EQ(result.unobservedLandmarks, 1u);
  EXPECT_EQ(result.landmarks[1].params, Eigen::Vector2d(-4.0, 2.0));
  EXPECT_EQ(result.landmarks[1].observations, 0);
}

// A column of radius 0.25 m in the middle of the square loop, seen from every side: each
// sighting is the surface point facing 0.15 m behind the robot (models::observeCylinderPoint
// with the default cylinder_view_lag_m, exact). The
// smoother starts it at its first surface point with radius 0 and must recover both the
// centre and the radius (the prior, 0.1 m, pulls the radius by about r sigma_z^2 /
// (n sigma_prior^2) ~ 1e-4 m); the true point reflectors keep radius 0 (lower bound).
TEST(SmoothSmoother, RecoversTheRadiusOfACylinderSeenFromEverySide)
{
  const TrueFeatures world = handMadeRoom();
  const std::vector<Pose2> truth = squareLoop();
  const Eigen::Vector2d centre(1.0, 0.9);
  const double radius = 0.25;
  SmootherInput input;
  input.odometry = truth;
  input.initialPoses = truth;
  for (std::size_t i = 0; i < world.pointReflectors.size(); ++i)
    input.landmarks.push_back(pointLandmark(static_cast<int>(i), world.pointReflectors[i].x + 0.05,
                                            world.pointReflectors[i].y - 0.05));
  for (std::size_t w = 0; w < world.walls.size(); ++w)
  {
    results::Landmark line;
    line.id = 100 + static_cast<int>(w);
    line.type = results::LandmarkType::Line;
    line.params = wallInRobotFrame({0, 0, 0}, world.walls[w]);
    input.landmarks.push_back(line);
  }
  input.associations = exactObservations(truth, world);
  const int columnId = 50;
  for (std::size_t step = 0; step < truth.size(); ++step)
  {
    const Eigen::Vector3d robot(truth[step].x, truth[step].y, truth[step].phi);
    if ((robot.head<2>() - centre).norm() < radius + 0.1) continue;
    const Eigen::Vector2d z = models::observeCylinderPoint<double>(robot, centre, radius, Eigen::Vector2d(-0.15, 0.0));
    input.associations.push_back(pointObservation(step, columnId, z.x(), z.y(), 0.01));
  }
  const Eigen::Vector3d first(truth[0].x, truth[0].y, truth[0].phi);
  const Eigen::Vector2d firstSurface = models::cylinderSurfacePoint<double>(first.head<2>(), centre, radius);
  input.landmarks.push_back(pointLandmark(columnId, firstSurface.x(), firstSurface.y()));

  const SmootherResult result = smoothRun(input, plainLeastSquares());
  ASSERT_TRUE(result.summary.converged) << result.summary.report;
  const results::Landmark& column = result.landmarks.back();
  EXPECT_NEAR(column.radius, radius, 1e-3);
  EXPECT_NEAR((column.params - centre).norm(), 0.0, 1e-3);
  for (std::size_t i = 0; i < world.pointReflectors.size(); ++i)
  {
    EXPECT_LT(result.landmarks[i].radius, 1e-4) << "point reflector " << i;
    EXPECT_GE(result.landmarks[i].radius, 0.0) << "point reflector " << i;
  }

  // Exact data: what is left is the prior's cost, (0.25 / 0.1)^2 / 2 = 3.1.
  EXPECT_LT(result.summary.finalCost, 3.5);

  // With the radii held at the map's (0, the paper's points) the column is a point: no
  // radius, and sightings 0.25 m (25 sigma) off whatever centre it takes.
  SmootherOptions held = plainLeastSquares();
  held.radiusPriorStdM = 0;
  const SmootherResult points = smoothRun(input, held);
  EXPECT_EQ(points.landmarks.back().radius, 0.0);
  EXPECT_GT(points.summary.finalCost, 100.0);
}
