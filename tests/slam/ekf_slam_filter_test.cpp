// The EKF on synthetic feature streams from a hand-made world with known noise.

#include "synthetic_world.h"

#include <sonarslam/core/angle.h>
#include "slam/divergence_guard.h"
#include "slam/ekf_slam_filter.h"
#include <sonarslam/slam/slam_options.h>
#include <sonarslam/slam/slam_run.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>

using namespace sonarslam;
using namespace sonarslam::slam;
using namespace sonarslam::slam::testing;

namespace
{
// The filter's odometry model matching the synthetic odometry: 0.002 m per 0.05 m step
// (0.04 per metre) and 0.002 rad random plus 0.0005 rad bias per step, covered by a 0.003 rad
// floor (the bias is not white noise, so the model is a little pessimistic on purpose).
OdometryNoiseModel syntheticOdometryModel()
{
  OdometryNoiseModel m;
  m.sigmaXyPerM = 0.04;
  m.sigmaXyMin = 0.002;
  m.sigmaThetaPerRad = 0.0;
  m.sigmaThetaPerM = 0.0;
  m.sigmaThetaMin = 0.003;
  return m;
}

struct LoopRun
{
  std::vector<SyntheticStep> steps;
  std::unique_ptr<SlamRun> run;
};

LoopRun runLoops(const SlamOptions& options, int loops, unsigned seed)
{
  LoopRun r;
  r.steps = driveLoops(roomWorld(), loops, SyntheticNoise{}, seed);
  r.run = std::make_unique<SlamRun>(options, syntheticOdometryModel());
  for (const auto& s : r.steps) r.run->process(s.features);
  return r;
}

double positionError(const Pose2& a, const Pose2& b) { return std::hypot(a.x - b.x, a.y - b.y); }
}  // namespace

TEST(SlamEkfFilter, ThreeLoopsEndFarCloserToTruthThanOdometry)
{
  const LoopRun r = runLoops(SlamOptions{}, 3, 7);
  const Pose2 truth = r.steps.back().truth;
  const double odometryError = positionError(r.steps.back().odometry, truth);
  const double ekfError = positionError(r.run->trajectory().back().pose, truth);
  // The odometry heading bias alone (0.0005 rad x ~1200 steps = 0.6 rad) throws the odometry
  // far off; with 5 poles and 4 walls always in view the EKF stays within a few centimetres
  // (its final sigma is about 2 cm, 0.1 m is 5 sigma).
  EXPECT_GT(odometryError, 0.5);
  EXPECT_LT(ekfError, 0.10);
  EXPECT_LT(std::abs(angleDifference(r.run->trajectory().back().pose.phi, truth.phi)), degToRad(2.0));
}

TEST(SlamEkfFilter, MapHasExactlyTheWorldsLandmarksAndNoDuplicates)
{
  const LoopRun r = runLoops(SlamOptions{}, 3, 11);
  const auto map = r.run->map();
  const SyntheticWorld world = roomWorld();
  std::size_t points = 0, lines = 0;
  for (const auto& l : map)
  {
    if (l.type == results::LandmarkType::Point)
    {
      ++points;
      double nearest = std::numeric_limits<double>::infinity();
      for (const auto& p : world.points) nearest = std::min(nearest, (p - l.params).norm());
      EXPECT_LT(nearest, 0.10) << "point landmark " << l.id << " is not near any pole";
    }
    else
    {
      ++lines;
      ASSERT_TRUE(l.extent.has_value());
    }
  }
  // Five poles and four walls, each entered once: the tentative list and the ambiguity gate
  // must keep re-sightings from starting duplicates.
  EXPECT_EQ(points, world.points.size());
  EXPECT_EQ(lines, world.walls.size());
}

TEST(SlamEkfFilter, InnovationsStayInsideTwoSigmaWithACorrectNoiseModel)
{
  const LoopRun r = runLoops(SlamOptions{}, 2, 3);
  std::size_t inside = 0, total = 0;
  for (const auto& i : r.run->innovations())
    for (int k = 0; k < 2; ++k)
    {
      ++total;
      inside += std::abs(i.innovation[k]) <= i.bound2Sigma[k];
    }
  ASSERT_GT(total, 500u);
  // 95.4% of a Gaussian lies inside 2 sigma; a consistent filter shows at least 90% (the
  // margin covers linearisation and the not-quite-white heading bias).
  EXPECT_GT(double(inside) / double(total), 0.90);
}

TEST(SlamEkfFilter, AtMostOnePointAndOneLineUpdatePerStepByDefault)
{
  const LoopRun r = runLoops(SlamOptions{}, 1, 5);
  std::map<std::size_t, std::pair<int, int>> perStep;  // step -> (point updates, line updates)
  for (const auto& a : r.run->associations())
    if (!a.initialised) (a.type == results::LandmarkType::Point ? perStep[a.step].first : perStep[a.step].second)++;
  ASSERT_FALSE(perStep.empty());
  for (const auto& [step, counts] : perStep)
  {
    EXPECT_LE(counts.first, 1) << "step " << step;
    EXPECT_LE(counts.second, 1) << "step " << step;
  }
}

TEST(SlamEkfFilter, SequentialAndJointUpdatesAgree)
{
  // MRPT's scalar-at-a-time update is exact only for uncorrelated innovation components; the
  // filter decorrelates them, so it must reproduce the full-gain update. The one remaining
  // difference is second order: the base class predicts the second observation of a step at
  // the state the first one updated (the joint update predicts both at the prior). Over a loop
  // of 300 steps that stays below 0.05 mm, against estimation errors of centimetres; a wrong
  // decorrelation (whitening alone, no rotation) shows up as 10 mm over the same loop.
  SlamOptions sequential, joint;
  joint.updateMethod = "joint";
  const LoopRun a = runLoops(sequential, 1, 9);
  const LoopRun b = runLoops(joint, 1, 9);
  const Eigen::VectorXd xa = a.run->filter().stateVector(), xb = b.run->filter().stateVector();
  ASSERT_EQ(xa.size(), xb.size());
  EXPECT_LT((xa - xb).cwiseAbs().maxCoeff(), 5e-5);
  EXPECT_LT((a.run->filter().robotCovariance() - b.run->filter().robotCovariance()).cwiseAbs().maxCoeff(),
            1e-9);
}

TEST(SlamEkfFilter, ASingleOutlierNeverEntersTheMap)
{
  auto steps = driveLoops(roomWorld(), 1, SyntheticNoise{}, 13);
  // A ghost point 1.5 m ahead at one step only.
  detect::PointFeature ghost;
  ghost.position = Point2(1.5, 0.2);
  ghost.covariance = Eigen::Matrix2d::Identity() * 4e-4;
  steps[40].features.points.push_back(ghost);
  SlamRun run(SlamOptions{}, syntheticOdometryModel());
  for (const auto& s : steps) run.process(s.features);
  EXPECT_EQ(run.map().size(), roomWorld().points.size() + roomWorld().walls.size());
}

TEST(SlamEkfFilter, AblationSwitchesKeepOneFeatureTypeOut)
{
  SlamOptions noLines;
  noLines.useLines = false;
  const LoopRun r = runLoops(noLines, 1, 5);
  for (const auto& l : r.run->map()) EXPECT_EQ(l.type, results::LandmarkType::Point);
  EXPECT_EQ(r.run->counts().linesOffered, 0u);
}

TEST(SlamEkfFilter, DivergenceGuardNamesTheStepOfACorruptedOdometry)
{
  auto steps = driveLoops(roomWorld(), 1, SyntheticNoise{}, 17);
  steps[50].features.odometry.x = std::numeric_limits<double>::quiet_NaN();
  SlamRun run(SlamOptions{}, syntheticOdometryModel());
  try
  {
    for (const auto& s : steps) run.process(s.features);
    FAIL() << "a NaN odometry pose must stop the run";
  }
  catch (const DivergenceError& e)
  {
    EXPECT_NE(std::string(e.what()).find("step 50"), std::string::npos) << e.what();
  }
}

TEST(SlamEkfFilter, DivergenceGuardRejectsAnIndefiniteCovariance)
{
  Eigen::VectorXd x = Eigen::VectorXd::Zero(7);
  StateCovariance P = StateCovariance::Identity(7, 7);
  EXPECT_NO_THROW(checkFilterHealth(x, P, 3, 0.3, 1e-6, HealthCheck::Full));
  // Every diagonal entry, 2x2 block and robot-landmark block is fine, but the two landmarks'
  // x are "correlated" beyond 1: a negative eigenvalue (1 - 1.5) only the full check sees.
  P(3, 5) = P(5, 3) = 1.5;
  EXPECT_NO_THROW(checkFilterHealth(x, P, 3, 0.3, 1e-6, HealthCheck::Quick));
  EXPECT_THROW(checkFilterHealth(x, P, 3, 0.3, 1e-6, HealthCheck::Full), DivergenceError);
  P(3, 5) = 0.0;  // now asymmetric
  EXPECT_THROW(checkFilterHealth(x, P, 3, 0.3, 1e-6, HealthCheck::Full), DivergenceError);
  // The robot's y and the first landmark's x correlated beyond 1: the quick check's
  // robot-landmark block sees it (tests/slam/divergence_guard_test.cpp has more cases).
  P = StateCovariance::Identity(7, 7);
  P(1, 3) = P(3, 1) = 1.5;
  EXPECT_THROW(checkFilterHealth(x, P, 3, 0.3, 1e-6, HealthCheck::Quick), DivergenceError);
}

TEST(SlamEkfFilter, MalformedFeaturesAreRejectedWithTheStep)
{
  auto steps = driveLoops(roomWorld(), 1, SyntheticNoise{}, 19);
  steps[5].features.points.at(0).covariance(1, 1) = -1.0;
  SlamRun run(SlamOptions{}, syntheticOdometryModel());
  try
  {
    for (const auto& s : steps) run.process(s.features);
    FAIL() << "a negative variance must be rejected";
  }
  catch (const std::invalid_argument& e)
  {
    EXPECT_NE(std::string(e.what()).find("step 5 point feature 0"), std::string::npos) << e.what();
  }
}

TEST(SlamEkfFilter, PointUpdateIntervalSpacesTheUpdatesOfEachPoint)
{
  SlamOptions spaced;
  spaced.pointUpdateIntervalSteps = 5;
  const LoopRun r = runLoops(spaced, 1, 5);
  std::map<int, std::size_t> lastUpdate;
  std::size_t updates = 0;
  for (const auto& a : r.run->associations())
  {
    if (a.type != results::LandmarkType::Point || a.initialised) continue;
    ++updates;
    if (lastUpdate.count(a.landmarkId)) EXPECT_GE(a.step - lastUpdate[a.landmarkId], 5u) << "landmark " << a.landmarkId;
    lastUpdate[a.landmarkId] = a.step;
  }
  // Five poles share the steps: still an update on most steps.
  EXPECT_GT(updates, r.steps.size() / 2);
}

namespace
{
/// One point feature of the pole at world (2, 1) seen from the robot at (x, 0, 0).
detect::StepFeatures poleSeenFrom(std::size_t step, double x, const Eigen::Matrix2d& covariance)
{
  detect::StepFeatures f;
  f.step = step;
  f.time = 0.1 * double(step);
  detect::PointFeature p;
  p.position = {2.0 - x, 1.0};
  p.covariance = covariance;
  f.points.push_back(p);
  return f;
}

/// The covariances the filter used for the point updates (not initialisations), in order.
std::vector<Eigen::Matrix2d> pointUpdateCovariances(const std::vector<results::Association>& records)
{
  std::vector<Eigen::Matrix2d> out;
  for (const auto& a : records)
    if (a.type == results::LandmarkType::Point && !a.initialised) out.push_back(a.covariance);
  return out;
}
}  // namespace

TEST(SlamEkfFilter, PointUpdatesWithinTheCorrelationTravelCountAsOneSighting)
{
  // A robot standing still sees one pole again and again: TBF would give it the same window
  // arcs each time, so the n-th update within point_correlation_travel_m uses n x R, and
  // after driving farther than that the next update is independent again (R). With the
  // inflation off every update uses R.
  const Eigen::Matrix2d R = (Eigen::Matrix2d() << 4e-4, 1e-4, 1e-4, 2e-4).finished();
  for (const double correlationTravel : {1.0, 0.0})
  {
    SlamOptions options;
    options.pointCorrelationTravelM = correlationTravel;
    options.useLines = false;
    EkfSlamFilter filter(options, OdometryNoiseModel{});
    filter.start(Pose2(0, 0, 0));
    std::vector<results::Association> records;
    auto keep = [&](const StepReport& report) {
      records.insert(records.end(), report.associations.begin(), report.associations.end());
    };
    std::size_t step = 0;
    for (; step < 8; ++step) keep(filter.processStep(poleSeenFrom(step, 0.0, R), Eigen::Vector3d::Zero()));
    const std::size_t standingUpdates = pointUpdateCovariances(records).size();
    // Three sightings confirm the pole (the third initialises it), the next five update it.
    ASSERT_EQ(standingUpdates, 5u);
    double x = 0.0;
    for (int k = 0; k < 12; ++k, ++step)  // 1.2 m without seeing the pole
    {
      x += 0.1;
      keep(filter.processStep(detect::StepFeatures{step, 0.1 * double(step), {}, {}, {}},
                              Eigen::Vector3d(0.1, 0, 0)));
    }
    keep(filter.processStep(poleSeenFrom(step, x, R), Eigen::Vector3d::Zero()));
    const auto used = pointUpdateCovariances(records);
    ASSERT_EQ(used.size(), standingUpdates + 1);
    for (std::size_t n = 0; n < standingUpdates; ++n)
    {
      const double factor = correlationTravel > 0 ? double(n + 1) : 1.0;
      EXPECT_NEAR((used[n] - factor * R).norm(), 0.0, 1e-15) << "update " << n + 1;
    }
    EXPECT_NEAR((used.back() - R).norm(), 0.0, 1e-15);
  }
}

TEST(SlamEkfFilter, EstimatesTheScaleErrorOfTheOdometrysTurns)
{
  // A robot turning on the spot among four poles 2 m away; its odometry reports every true
  // turn of 0.1 rad as 0.105 (a wheelbase 5 % short), the scenario's kind of error. The
  // filter models true turn = reported x (1 + s), so s must converge to 1/1.05 - 1 = -0.0476,
  // well inside its prior (sigma 0.1 here), and the heading stay right after 20 rad of turning
  // (uncorrected, the scale error alone would be 1 rad off).
  SlamOptions options;
  options.initialSigmaTurnScale = 0.1;
  options.pointCorrelationTravelM = 0;  // exact features here, no TBF window behind them
  options.maxPointUpdatesPerStep = 4;
  options.useLines = false;
  EkfSlamFilter filter(options, OdometryNoiseModel{});
  filter.start(Pose2(0, 0, 0));
  const std::vector<Eigen::Vector2d> poles{{2, 0}, {0, 2}, {-2, 0}, {0, -2}};
  double trueHeading = 0;
  for (std::size_t step = 0; step < 200; ++step)
  {
    detect::StepFeatures f;
    f.step = step;
    f.time = 0.1 * double(step);
    for (const auto& p : poles)
    {
      detect::PointFeature feature;
      const Eigen::Vector2d inRobot = Eigen::Rotation2Dd(-trueHeading) * p;
      feature.position = {inRobot.x(), inRobot.y()};
      feature.covariance = 1e-4 * Eigen::Matrix2d::Identity();
      f.points.push_back(feature);
    }
    filter.processStep(f, Eigen::Vector3d(0, 0, step == 0 ? 0.0 : 0.105));
    if (step > 0) trueHeading += 0.1;
  }
  const double truth = 1.0 / 1.05 - 1.0;
  EXPECT_NEAR(filter.turnScaleError(), truth, 3 * filter.turnScaleErrorSigma());
  EXPECT_NEAR(filter.turnScaleError(), truth, 0.002);
  EXPECT_LT(filter.turnScaleErrorSigma(), 0.01);  // learnt, not left at the prior
  EXPECT_LT(std::abs(angleDifference(filter.robotPose().phi, trueHeading)), degToRad(0.5));
}

TEST(SlamEkfFilter, AWallSeenAfterTheEstimateDriftedStartsNoSecondLine)
{
  // The robot drives along the wall y = -1 seeing it every step; then its odometry claims a
  // 0.15 m sideways jump that did not happen. The wall, measured 1 m away as before, no
  // longer fits the association gate (predicted 1.15 m, sigma about 1 cm): without the
  // retrace test its sightings would confirm a second, parallel line; with it (offset gate
  // 0.25 m) the map keeps one line, whose extent the retraced pieces keep growing (else the
  // drive would leave it behind and start a line beyond its end). Retrace gate 0 shows the
  // second line does appear.
  for (const double retraceGate : {0.25, 0.0})
  {
    SlamOptions options;
    options.retraceLineRhoGateM = retraceGate;
    options.usePoints = false;
    EkfSlamFilter filter(options, OdometryNoiseModel{});
    filter.start(Pose2(0, 0, 0));
    for (std::size_t step = 0; step < 30; ++step)
    {
      detect::StepFeatures f;
      f.step = step;
      f.time = 0.1 * double(step);
      detect::LineFeature wall;
      wall.rho = 1.0;
      wall.alpha = -kPi / 2;
      wall.covariance = Eigen::Vector2d(1e-4, 1e-4).asDiagonal();
      wall.endpointA = {-0.2, -1.0};
      wall.endpointB = {0.2, -1.0};
      f.lines.push_back(wall);
      const Eigen::Vector3d increment(step == 0 ? 0.0 : 0.1, step == 15 ? 0.15 : 0.0, 0.0);
      filter.processStep(f, increment);
    }
    std::size_t lines = 0;
    for (const auto& l : filter.landmarks()) lines += l.type == results::LandmarkType::Line;
    EXPECT_EQ(lines, retraceGate > 0 ? 1u : 2u) << "retrace gate " << retraceGate;
  }
}

// The map frame is fixed by the start pose only: no sighting of landmarks from the robot can
// tell where the whole scene (robot and map) is in the world or which way it faces. So with an
// uncertain start the robot's heading sigma can never fall below the start's heading sigma, nor
// its x and y sigmas below the start's (information along the unobservable directions N, a
// rotation and two translations of everything, stays at the start's: var(theta) >=
// 1 / (N^T P^-1 N) = sigma_theta0^2). The standard EKF linearises at estimates that change
// between steps, its linearised system loses those directions and the sigmas fall below the
// start's (spurious information, the known EKF-SLAM inconsistency); first-estimates Jacobians
// keep them (Huang, Mourikis and Roumeliotis 2008).
TEST(SlamEkfFilter, FirstEstimatesJacobiansGainNoInformationAboutTheUnobservableStart)
{
  const std::vector<SyntheticStep> steps = driveLoops(roomWorld(), 2, SyntheticNoise{}, 5);
  const auto smallestSigmas = [&](JacobianPoint jacobians) {
    SlamOptions options;
    options.jacobians = jacobians;
    options.initialSigmaXyM = 0.2;
    options.initialSigmaThetaDeg = 5.0;
    SlamRun run(options, syntheticOdometryModel());
    Eigen::Vector3d smallest = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
    for (const auto& s : steps)
    {
      run.process(s.features);
      smallest = smallest.cwiseMin(run.filter().robotCovariance().diagonal().cwiseSqrt());
    }
    EXPECT_GT(run.filter().landmarkCount(), 5u);
    return smallest;
  };
  const Eigen::Vector3d fej = smallestSigmas(JacobianPoint::FirstEstimates);
  const Eigen::Vector3d standard = smallestSigmas(JacobianPoint::Current);
  EXPECT_GE(fej.x(), 0.2 * (1 - 1e-6));
  EXPECT_GE(fej.y(), 0.2 * (1 - 1e-6));
  EXPECT_GE(fej.z(), degToRad(5.0) * (1 - 1e-6));
  // The standard EKF does gain that spurious information.
  EXPECT_LT(standard.z(), degToRad(5.0) * 0.99) << standard.transpose();
}
