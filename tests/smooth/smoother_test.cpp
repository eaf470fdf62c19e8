#include "hand_made_world.h"

#include <Eigen/Dense>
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
  input.odometryNoise.growth = slam::OdometryNoiseGrowth::Linear;
  input.odometryNoise.sigmaXyPerM = 0.1;                 // 0.1 m over the 1 m increment
  input.odometryNoise.sigmaXyPerRad = 0.0;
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

namespace
{
/// Three poses on the x axis, odometry 1 m per step (sigma 0.1 m), one point landmark seen 3.0
/// ahead from pose 0 and 0.8 ahead from pose 2, sigma 0.1 m. With a1, a2 the poses' x and b the
/// landmark's, the whole run minimises
///   (a1 - 1)^2 + (a2 - a1 - 1)^2 + (b - 3)^2 + (b - a2 - 0.8)^2
///   ->  2 a1 - a2 = 0, -a1 + 2 a2 - b = 0.2, 2 b - a2 = 3.8  ->  a1 = 1.05, a2 = 2.1, b = 2.95:
/// the sighting from pose 2 pulls pose 1 back by 5 cm. The measurements up to step 1 are the
/// odometry to pose 1 and the sighting from pose 0, which says nothing about pose 1: a1 = 1.
SmootherInput threePoseProblem()
{
  SmootherInput input = twoPoseProblem();
  input.odometry = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  input.initialPoses = {{0, 0, 0}, {1.2, 0.1, 0.02}, {2.3, -0.1, 0.05}};
  input.landmarks = {pointLandmark(7, 3.3, 0.2)};
  input.associations = {pointObservation(0, 7, 3.0, 0.0, 0.1), pointObservation(2, 7, 0.8, 0.0, 0.1)};
  return input;
}
}  // namespace

TEST(SmoothSmoother, TheTurnScaleStartsFromAndIsHeldByTheFiltersPrior)
{
  // [slam] initial_turn_scale and initial_sigma_turn_scale are the smoother's prior on s too
  // (one odometry model for both): two poses, a reported turn in place of 1 rad and nothing
  // else measured, so the optimum is the prior's mean, s = 0.01, and pose 1 turned by
  // 1 x (1 + s) = 1.01 rad, every residual 0. With the default mean 0 the turn is as reported.
  for (const double mean : {0.01, 0.0})
  {
    SmootherInput input;
    input.odometry = {{0, 0, 0}, {0, 0, 1.0}};
    input.initialPoses = input.odometry;
    input.odometryNoise.sigmaThetaPerRad = 0.01;
    SmootherOptions options = plainLeastSquares();
    options.turnScalePriorMean = mean;
    options.turnScalePriorStd = 0.001;
    const SmootherResult result = smoothRun(input, options);
    ASSERT_TRUE(result.summary.converged) << result.summary.report;
    ASSERT_TRUE(result.turnScaleError.has_value());
    EXPECT_NEAR(*result.turnScaleError, mean, 1e-9) << mean;
    EXPECT_NEAR(result.poses[1].phi, 1.0 + mean, 1e-9) << mean;
    EXPECT_NEAR(result.summary.finalCost, 0.0, 1e-12) << mean;
  }
}

TEST(SmoothSmoother, APrefixHoldsTheMeasurementsUpToItsLastStepAlone)
{
  SmootherInput input = threePoseProblem();
  results::ReadingUpdate reading;
  reading.landmarkId = 7;
  reading.type = results::LandmarkType::Point;
  reading.step = 2;
  input.readings = {reading};
  const SmootherInput prefix = prefixOf(input, 1);
  ASSERT_EQ(prefix.odometry.size(), 2u);
  ASSERT_EQ(prefix.initialPoses.size(), 2u);
  EXPECT_DOUBLE_EQ(prefix.initialPoses[1].x, 1.2);
  ASSERT_EQ(prefix.associations.size(), 1u);
  EXPECT_EQ(prefix.associations[0].step, 0u);
  EXPECT_TRUE(prefix.readings.empty());
  EXPECT_EQ(prefix.landmarks.size(), 1u);
  EXPECT_EQ(prefixOf(input, 2).associations.size(), 2u);
  EXPECT_EQ(prefixOf(input, 2).readings.size(), 1u);
  EXPECT_THROW(prefixOf(input, 3), std::invalid_argument);
  EXPECT_THROW(smoothCausally(input, plainLeastSquares(), 0), std::invalid_argument);
}

TEST(SmoothSmoother, APrefixSeesAWallAsFarAsItsReadingsUpToItsLastStep)
{
  // The wall y = 1 (rho 1, alpha 90 degrees), mapped over x in [-5, 5] by the whole run, read by
  // a left sonar at the robot's centre from the initial poses x = 0, 1.2 and 2.3: the feet of
  // the readings are (0, 1), (1.2, 1), (2.3, 1). A prefix's wall spans the feet up to its last
  // step (its right-angle factor needs right_angle_min_length_m of it); a wall without
  // readings there has no extent, whatever the map says.
  SmootherInput input = threePoseProblem();
  results::Landmark wall;
  wall.id = 100;
  wall.type = results::LandmarkType::Line;
  wall.params = {1.0, kPi / 2};
  wall.extent = std::array<Point2, 2>{Point2(-5, 1), Point2(5, 1)};
  results::Landmark unread = wall;
  unread.id = 101;
  input.landmarks = {input.landmarks[0], wall, unread};
  for (std::size_t k = 0; k < 3; ++k)
  {
    results::ReadingUpdate r;
    r.step = k;
    r.landmarkId = 100;
    r.type = results::LandmarkType::Line;
    r.transducer = Pose2(0, 0, kPi / 2);
    r.range = 1.0;
    r.sigma = 0.01;
    input.readings.push_back(r);
  }
  const auto extentOf = [&](std::size_t last, std::size_t landmark) { return prefixOf(input, last).landmarks[landmark].extent; };
  const auto spans = [&](std::size_t last, double from, double to) {
    const auto e = extentOf(last, 1);
    ASSERT_TRUE(e.has_value()) << last;
    EXPECT_NEAR(std::min((*e)[0].x, (*e)[1].x), from, 1e-12) << last;
    EXPECT_NEAR(std::max((*e)[0].x, (*e)[1].x), to, 1e-12) << last;
    EXPECT_NEAR((*e)[0].y, 1.0, 1e-12);
    EXPECT_NEAR((*e)[1].y, 1.0, 1e-12);
  };
  spans(0, 0.0, 0.0);
  spans(1, 0.0, 1.2);
  spans(2, 0.0, 2.3);
  EXPECT_FALSE(extentOf(2, 2).has_value());
}

TEST(SmoothSmoother, TheCausalOptimumUsesNothingOfWhatComesAfterEachStep)
{
  // threePoseProblem: the whole run puts pose 1 at 1.05, the measurements up to step 1 at 1.
  const SmootherInput input = threePoseProblem();
  const SmootherResult whole = smoothRun(input, plainLeastSquares());
  ASSERT_TRUE(whole.summary.converged) << whole.summary.report;
  EXPECT_NEAR(whole.poses[1].x, 1.05, 1e-7);
  EXPECT_NEAR(whole.poses[2].x, 2.1, 1e-7);
  std::vector<std::pair<std::size_t, std::size_t>> told;
  const CausalOptimum causal = smoothCausally(input, plainLeastSquares(), 1,
                                              [&](std::size_t done, std::size_t all) { told.emplace_back(done, all); });
  ASSERT_EQ(causal.steps, (std::vector<std::size_t>{1, 2}));
  ASSERT_EQ(causal.poses.size(), 2u);
  EXPECT_NEAR(causal.poses[0].x, 1.0, 1e-7);
  EXPECT_NEAR(causal.poses[0].y, 0.0, 1e-7);
  EXPECT_NEAR(causal.poses[0].phi, 0.0, 1e-7);
  // The last step's prefix is the whole run.
  EXPECT_NEAR(causal.poses[1].x, 2.1, 1e-7);
  EXPECT_EQ(causal.converged, 2u);
  EXPECT_EQ(told, (std::vector<std::pair<std::size_t, std::size_t>>{{1, 2}, {2, 2}}));
  // Every 5 steps of a 3-step run: the last step alone.
  EXPECT_EQ(smoothCausally(input, plainLeastSquares(), 5).steps, (std::vector<std::size_t>{2}));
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

// Walls seen only by raw readings, from poses whose initial values drift (2 cm and 1 degree a
// step), the readings 0.34 % short (k = -0.0034, a room 2 degrees C warmer than the sonar's
// calibration). Odometry and readings are exact, so the optimum is the truth: every pose,
// every wall and k (under a prior of sigma 1, which moves it by k sigma_k^2 / 1: nothing).
TEST(SmoothSmoother, WallReadingsFromKnownPosesRecoverThePosesTheWallsAndTheRangeScale)
{
  const TrueFeatures world = handMadeRoom();
  const std::vector<Pose2> truth = squareLoop();
  const double k = -0.0034;
  SmootherInput input;
  input.odometry = truth;
  for (std::size_t i = 0; i < truth.size(); ++i)
  {
    const double drift = degToRad(1.0) * static_cast<double>(i);
    input.initialPoses.push_back({truth[i].x + 0.02 * i, truth[i].y - 0.01 * i, truth[i].phi + drift});
  }
  input.landmarks = wallLandmarksOff(world);
  input.readings = exactWallReadings(truth, world, k, 0.01);
  ASSERT_GT(input.readings.size(), 50u);

  SmootherOptions options = plainLeastSquares();
  options.rangeScalePriorStd = 1.0;
  const SmootherResult result = smoothRun(input, options);
  ASSERT_TRUE(result.summary.converged) << result.summary.report;
  EXPECT_EQ(result.readingFactors, input.readings.size());
  EXPECT_EQ(result.lineFactors, 0u);
  ASSERT_TRUE(result.rangeScaleError.has_value());
  EXPECT_NEAR(*result.rangeScaleError, k, 1e-7);
  ASSERT_TRUE(result.rangeScaleErrorSigma.has_value());
  EXPECT_GT(*result.rangeScaleErrorSigma, 0.0);
  EXPECT_LT(*result.rangeScaleErrorSigma, 0.01);  // the readings, not the prior, know k
  EXPECT_LT(worstPositionError(result.poses, truth), 1e-6);
  for (std::size_t i = 0; i < truth.size(); ++i)
    EXPECT_NEAR(angleDifference(result.poses[i].phi, truth[i].phi), 0.0, 1e-6) << "step " << i;
  for (std::size_t w = 0; w < world.walls.size(); ++w)
  {
    const Eigen::Vector2d expected = wallInRobotFrame({0, 0, 0}, world.walls[w]);
    EXPECT_NEAR(result.landmarks[w].params[0], expected[0], 1e-6) << "wall " << w;
    EXPECT_NEAR(angleDifference(result.landmarks[w].params[1], expected[1]), 0.0, 1e-6) << "wall " << w;
  }

  // Under the filter's prior N(0, 0.005^2) the estimate is the Gaussian product of the
  // prior and what the readings alone say (k, with the sigma_k the weak prior left):
  // k 0.005^2 / (0.005^2 + sigma_k^2).
  options.rangeScalePriorStd = 0.005;
  const SmootherResult filterPrior = smoothRun(input, options);
  ASSERT_TRUE(filterPrior.rangeScaleError.has_value());
  const double sk2 = *result.rangeScaleErrorSigma * *result.rangeScaleErrorSigma;
  EXPECT_NEAR(*filterPrior.rangeScaleError, k * 0.005 * 0.005 / (0.005 * 0.005 + sk2), 1e-6);
}

// The odometry turns every corner by 95 degrees instead of 90 (a turn scale error of 5.6 %),
// its noise model lax (0.3 rad per rad, 27 degrees a corner): alone it ends the loop almost
// half a metre off. Exact readings of the walls (sigma 1 mm) bring every pose back to within
// 2 cm; a smoother that ignored them would not. Not to the millimetre: the readings tell the
// heading only through the transducers' 0.2 m lever, and the odometry's 5-degree turn errors
// still pull against them.
TEST(SmoothSmoother, ReadingsCorrectWhatTheOdometryGetsWrong)
{
  const TrueFeatures world = handMadeRoom();
  const std::vector<Pose2> truth = squareLoop();
  SmootherInput input;
  input.odometryNoise.sigmaThetaPerRad = 0.3;
  Pose2 odometry = truth[0];
  input.odometry.push_back(odometry);
  for (std::size_t i = 1; i < truth.size(); ++i)
  {
    Pose2 increment = between(truth[i - 1], truth[i]);
    increment.phi *= 95.0 / 90.0;
    odometry = compose(odometry, increment);
    input.odometry.push_back(odometry);
  }
  input.initialPoses = input.odometry;
  input.landmarks = wallLandmarksOff(world);
  input.readings = exactWallReadings(truth, world, 0.0, 0.001);

  const SmootherResult withReadings = smoothRun(input, plainLeastSquares());
  ASSERT_TRUE(withReadings.summary.converged) << withReadings.summary.report;
  SmootherInput withoutReadings = input;
  withoutReadings.readings.clear();
  const SmootherResult odometryOnly = smoothRun(withoutReadings, plainLeastSquares());
  EXPECT_GT(worstPositionError(odometryOnly.poses, truth), 0.2);
  EXPECT_LT(worstPositionError(withReadings.poses, truth), 0.02);
}

// The EKF updated wall 100 with readings (the feature that initialised it was its only
// update with a feature), wall 101 only with features: the smoother keeps 100's initialising
// feature and its readings, and every feature of 101. Point 200 was read at steps 1 and 2 and
// then updated with its features (a column whose radius passed point_readings_max_radius_m):
// its features at steps 1 and 2 go, the one at step 3 stays; a wall keeps none after its
// last reading (100's at step 2).
TEST(SmoothSmoother, ReadingsReplaceTheFeaturesOfTheLandmarksTheyUpdated)
{
  SmootherInput input;
  const auto line = [](std::size_t step, int id, bool initialised) {
    results::Association a;
    a.step = step;
    a.landmarkId = id;
    a.type = results::LandmarkType::Line;
    a.measurement = {1.0, 0.0};
    a.initialised = initialised;
    return a;
  };
  const auto point = [&](std::size_t step, int id, bool initialised) {
    results::Association a = line(step, id, initialised);
    a.type = results::LandmarkType::Point;
    return a;
  };
  input.associations = {line(0, 100, true),   line(1, 100, false),  line(1, 101, true),
                        point(0, 200, true),  point(1, 200, false), line(2, 100, false),
                        line(2, 101, false),  point(2, 200, false), point(3, 200, false)};
  const auto reading = [](std::size_t step, int id, results::LandmarkType type) {
    results::ReadingUpdate r;
    r.step = step;
    r.landmarkId = id;
    r.type = type;
    return r;
  };
  input.readings = {reading(1, 100, results::LandmarkType::Line), reading(2, 200, results::LandmarkType::Point),
                    reading(1, 200, results::LandmarkType::Point)};
  EXPECT_EQ(useReadingsInPlaceOfFeatures(input), 4u);
  ASSERT_EQ(input.associations.size(), 5u);
  EXPECT_TRUE(input.associations[0].landmarkId == 100 && input.associations[0].initialised);
  EXPECT_TRUE(input.associations[1].landmarkId == 101 && input.associations[1].initialised);
  EXPECT_TRUE(input.associations[2].landmarkId == 200 && input.associations[2].initialised);
  EXPECT_TRUE(input.associations[3].landmarkId == 101 && !input.associations[3].initialised);
  EXPECT_TRUE(input.associations[4].landmarkId == 200 && input.associations[4].step == 3);
}

// A reading of a landmark the map does not have, or of a line landmark as a point, is named.
TEST(SmoothSmoother, InconsistentReadingsAreAClearError)
{
  SmootherInput input = twoPoseProblem();
  results::ReadingUpdate r;
  r.step = 1;
  r.landmarkId = 8;
  r.type = results::LandmarkType::Point;
  r.range = 1.0;
  r.sigma = 0.01;
  input.readings = {r};
  const auto message = [&] {
    try
    {
      smoothRun(input, plainLeastSquares());
    }
    catch (const std::invalid_argument& e)
    {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message().find("reading 0 (step 1, landmark 8): no such landmark"), std::string::npos) << message();
  input.readings[0].landmarkId = 7;
  input.readings[0].type = results::LandmarkType::Line;
  EXPECT_NE(message().find("type line but the landmark is a point"), std::string::npos) << message();
  input.readings[0].type = results::LandmarkType::Point;
  input.readings[0].step = 2;
  EXPECT_NE(message().find("step beyond the 2 poses"), std::string::npos) << message();
}

TEST(SmoothSmoother, WallsAreTiedAtRightAnglesAsTheFilterTiesThem)
{
  // One pose at the origin (the gauge, held) sees two walls, each once: x = 2 (rho 2, alpha 0,
  // alpha sigma 0.1 degree) and y = 3 read 1 degree off square (rho 3, alpha 91 degrees, sigma
  // 2 degrees), both seen over 4 m. With [slam] right_angle_sigma_deg = 0.2 the smoother adds
  // (alpha_b - alpha_a - 90 deg) / 0.2 deg, and least squares over the two directions (rho
  // decouples at the origin), in degrees with weights wa = 1 / 0.1^2, wb = 1 / 2^2, wc = 1 / 0.2^2:
  //   (wa + wc) a - wc b = -90 wc,  -wc a + (wb + wc) b = 91 wb + 90 wc.
  // A third wall 10 degrees off square (beyond the 3-degree tolerance) and a fourth 1 m long
  // get no factor.
  const auto line = [](int id, double rho, double alphaDeg, double length) {
    results::Landmark l;
    l.id = id;
    l.type = results::LandmarkType::Line;
    l.params = {rho, degToRad(alphaDeg)};
    const Eigen::Vector2d n(std::cos(degToRad(alphaDeg)), std::sin(degToRad(alphaDeg))), t(-n.y(), n.x());
    const Eigen::Vector2d a = rho * n - 0.5 * length * t, b = rho * n + 0.5 * length * t;
    l.extent = std::array<Point2, 2>{Point2(a.x(), a.y()), Point2(b.x(), b.y())};
    return l;
  };
  const auto seen = [](int id, double rho, double alphaDeg, double sigmaDeg) {
    results::Association s;
    s.step = 0;
    s.landmarkId = id;
    s.type = results::LandmarkType::Line;
    s.measurement = {rho, degToRad(alphaDeg)};
    s.covariance = Eigen::Vector2d(1e-4, std::pow(degToRad(sigmaDeg), 2)).asDiagonal();
    return s;
  };
  SmootherInput input;
  input.odometry = {{0, 0, 0}};
  input.initialPoses = {{0, 0, 0}};
  input.landmarks = {line(1, 2.0, 0.0, 4.0), line(2, 3.0, 91.0, 4.0), line(3, 5.0, 100.0, 4.0),
                     line(4, 6.0, 1.0, 1.0)};
  input.associations = {seen(1, 2.0, 0.0, 0.1), seen(2, 3.0, 91.0, 2.0), seen(3, 5.0, 100.0, 2.0),
                        seen(4, 6.0, 1.0, 2.0)};
  SmootherOptions options = plainLeastSquares();
  options.rightAngleSigmaDeg = 0.2;
  const SmootherResult result = smoothRun(input, options);
  EXPECT_EQ(result.rightAngleFactors, 1u);
  const double wa = 1 / 0.01, wb = 1 / 4.0, wc = 1 / 0.04;
  Eigen::Matrix2d A;
  A << wa + wc, -wc, -wc, wb + wc;
  const Eigen::Vector2d expected = A.ldlt().solve(Eigen::Vector2d(-90 * wc, 91 * wb + 90 * wc));
  EXPECT_NEAR(radToDeg(result.landmarks[0].params[1]), expected[0], 1e-6);
  EXPECT_NEAR(radToDeg(result.landmarks[1].params[1]), expected[1], 1e-6);
  EXPECT_NEAR(radToDeg(result.landmarks[2].params[1]), 100.0, 1e-6);
  EXPECT_NEAR(radToDeg(result.landmarks[3].params[1]), 1.0, 1e-6);
  // Off, the walls keep their sightings' directions.
  options.rightAngleSigmaDeg = 0;
  const SmootherResult off = smoothRun(input, options);
  EXPECT_EQ(off.rightAngleFactors, 0u);
  EXPECT_NEAR(radToDeg(off.landmarks[1].params[1]), 91.0, 1e-6);
}
