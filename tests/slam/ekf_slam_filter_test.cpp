// The EKF on synthetic feature streams from a hand-made world with known noise.

#include "synthetic_world.h"

#include <sonarslam/core/angle.h>
#include "slam/divergence_guard.h"
#include "slam/ekf_slam_filter.h"
#include <sonarslam/slam/slam_options.h>
#include <sonarslam/slam/slam_run.h>

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <memory>

using namespace sonarslam;
using namespace sonarslam::slam;
using namespace sonarslam::slam::testing;

namespace
{
/// The options for a synthetic feature stream (no raw readings): walls updated by their line
/// features (default.ini's line_updates = readings would leave them without updates).
SlamOptions featureStreamOptions()
{
  SlamOptions o;
  o.lineUpdates = LineUpdates::Features;
  return o;
}

// The filter's odometry model matching the synthetic odometry: 0.002 m per 0.05 m step
// (0.04 per metre) and 0.002 rad random plus 0.0005 rad bias per step, covered by a 0.003 rad
// floor (the bias is not white noise, so the model is a little pessimistic on purpose).
OdometryNoiseModel syntheticOdometryModel()
{
  OdometryNoiseModel m;
  m.growth = OdometryNoiseGrowth::Linear;  // per step, as the synthetic odometry errs
  m.sigmaXyPerM = 0.04;
  m.sigmaXyPerRad = 0.0;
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

/// Step `step` (0.1 s apart) in which the robot sees the wall y = -1 below it (robot frame:
/// rho 1, alpha -pi/2, sigma 1 cm and 0.01 rad) as a segment from x = -halfLength to +halfLength.
detect::StepFeatures wallBelowSeen(std::size_t step, double halfLength)
{
  detect::StepFeatures f;
  f.step = step;
  f.time = 0.1 * double(step);
  detect::LineFeature wall;
  wall.rho = 1.0;
  wall.alpha = -kPi / 2;
  wall.covariance = Eigen::Vector2d(1e-4, 1e-4).asDiagonal();
  wall.endpointA = {-halfLength, -1.0};
  wall.endpointB = {halfLength, -1.0};
  f.lines.push_back(wall);
  return f;
}
}  // namespace

TEST(SlamEkfFilter, ThreeLoopsEndFarCloserToTruthThanOdometry)
{
  const LoopRun r = runLoops(featureStreamOptions(), 3, 7);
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
  const LoopRun r = runLoops(featureStreamOptions(), 3, 11);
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
  const LoopRun r = runLoops(featureStreamOptions(), 2, 3);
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
  const LoopRun r = runLoops(featureStreamOptions(), 1, 5);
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
  joint.updateMethod = UpdateMethod::Joint;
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
  spaced.pointUpdates = PointUpdates::Features;  // the TBF features' update policy
  spaced.pointUpdateIntervalSteps = 5;
  const LoopRun r = runLoops(spaced, 1, 5);
  std::map<int, std::size_t> lastUpdate;
  std::size_t updates = 0;
  for (const auto& a : r.run->associations())
  {
    if (a.type != results::LandmarkType::Point || a.initialised) continue;
    ++updates;
    if (lastUpdate.count(a.landmarkId))
    {
      EXPECT_GE(a.step - lastUpdate[a.landmarkId], 5u) << "landmark " << a.landmarkId;
    }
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
    options.pointUpdates = PointUpdates::Features;  // the inflation scheme of TBF features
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
      detect::StepFeatures nothingSeen;
      nothingSeen.step = step;
      nothingSeen.time = 0.1 * double(step);
      keep(filter.processStep(nothingSeen, Eigen::Vector3d(0.1, 0, 0)));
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

TEST(SlamEkfFilter, PointUpdateTravelSpacesEachPointsUpdatesByTheRobotsTravel)
{
  // The robot drives 0.1 m a step towards the pole at (2, 1), seeing it every step, then
  // stands still for five steps. Three sightings confirm it (the third, step 2, initialises
  // it); with point_update_travel_m = 0.35 the filter updates it at step 3 and then only once
  // the robot has driven 0.35 m or more since: steps 7 (0.4 m) and 11, and never while
  // standing (no travel, the same window arcs). Without the limit every later step updates
  // it: 3..16. Either way every sighting is recorded for the smoother (associations), the
  // ones between updates weighed as point_correlation_travel_m says (off here: R), while an
  // update uses R whatever that inflation.
  const Eigen::Matrix2d R = (Eigen::Matrix2d() << 4e-4, 1e-4, 1e-4, 2e-4).finished();
  for (const double updateTravel : {0.35, 0.0})
  {
    SlamOptions options;
    options.pointUpdates = PointUpdates::Features;
    options.pointCorrelationTravelM = 0.0;
    options.pointUpdateTravelM = updateTravel;
    options.useLines = false;
    EkfSlamFilter filter(options, OdometryNoiseModel{});
    filter.start(Pose2(0, 0, 0));
    std::vector<std::size_t> updateSteps, recordedSteps;
    for (std::size_t step = 0; step <= 16; ++step)
    {
      const bool driving = step >= 1 && step <= 11;
      const double x = 0.1 * double(std::min<std::size_t>(step, 11));
      const StepReport report = filter.processStep(
          poleSeenFrom(step, x, R), driving ? Eigen::Vector3d(0.1, 0, 0) : Eigen::Vector3d::Zero());
      for (const auto& i : report.innovations)
        if (i.type == results::LandmarkType::Point) updateSteps.push_back(i.step);
      for (const auto& a : report.associations)
        if (a.type == results::LandmarkType::Point && !a.initialised)
        {
          recordedSteps.push_back(a.step);
          EXPECT_NEAR((a.covariance - R).norm(), 0.0, 1e-15) << "step " << a.step;
        }
    }
    std::vector<std::size_t> everyStep;
    for (std::size_t k = 3; k <= 16; ++k) everyStep.push_back(k);
    const std::vector<std::size_t> spaced{3, 7, 11};
    EXPECT_EQ(updateSteps, updateTravel > 0 ? spaced : everyStep) << "point_update_travel_m " << updateTravel;
    EXPECT_EQ(recordedSteps, everyStep) << "point_update_travel_m " << updateTravel;
  }
  // With the inflation on (1 m) the filter's spaced updates still use R: the sightings
  // between them count in the smoother's weights, not in the filter's.
  SlamOptions options;
  options.pointUpdates = PointUpdates::Features;
  options.pointCorrelationTravelM = 1.0;
  options.pointUpdateTravelM = 0.35;
  options.useLines = false;
  EkfSlamFilter filter(options, OdometryNoiseModel{});
  filter.start(Pose2(0, 0, 0));
  std::vector<std::pair<std::size_t, Eigen::Matrix2d>> recorded;
  std::vector<std::size_t> updateSteps;
  for (std::size_t step = 0; step <= 11; ++step)
  {
    const StepReport report = filter.processStep(
        poleSeenFrom(step, 0.1 * double(step), R), step >= 1 ? Eigen::Vector3d(0.1, 0, 0) : Eigen::Vector3d::Zero());
    for (const auto& i : report.innovations)
      if (i.type == results::LandmarkType::Point) updateSteps.push_back(i.step);
    for (const auto& a : report.associations)
      if (a.type == results::LandmarkType::Point && !a.initialised) recorded.emplace_back(a.step, a.covariance);
  }
  EXPECT_EQ(updateSteps, (std::vector<std::size_t>{3, 7, 11}));
  ASSERT_EQ(recorded.size(), 9u);  // steps 3..11
  // Step 3 (the first, an update): R. Step 4, between updates: one sighting 0.1 m back within
  // 1 m, 2 R; step 7 (an update): R although six lie within 1 m; step 8: 0.1..0.5 m back, five
  // sightings (steps 3..7), 6 R.
  EXPECT_NEAR((recorded[0].second - R).norm(), 0.0, 1e-15);
  EXPECT_NEAR((recorded[1].second - 2.0 * R).norm(), 0.0, 1e-15);
  EXPECT_NEAR((recorded[4].second - R).norm(), 0.0, 1e-15);
  EXPECT_NEAR((recorded[5].second - 6.0 * R).norm(), 0.0, 1e-15);
}

TEST(SlamEkfFilter, PointSightingsBetweenUpdatesAreRecordedOutsideThePerStepLimit)
{
  // Two poles, at (2, 1) and (2, -1), seen every step while the robot drives 0.1 m a step;
  // one point update per step (the default limit), point_update_travel_m = 0.35. Both enter
  // the map at step 2; from step 4 on each step records a sighting of both for the smoother
  // (the limit counts the filter's updates, not those recordings), while the filter updates
  // at most one point per step and each pole at most once per 0.35 m.
  const Eigen::Matrix2d R = (Eigen::Matrix2d() << 4e-4, 1e-4, 1e-4, 2e-4).finished();
  SlamOptions options;
  options.pointUpdates = PointUpdates::Features;
  options.pointUpdateTravelM = 0.35;
  options.useLines = false;
  ASSERT_EQ(options.maxPointUpdatesPerStep, 1);
  EkfSlamFilter filter(options, OdometryNoiseModel{});
  filter.start(Pose2(0, 0, 0));
  std::map<int, std::vector<std::size_t>> updates;  // landmark id -> update steps
  for (std::size_t step = 0; step <= 12; ++step)
  {
    const double x = 0.1 * double(step);
    detect::StepFeatures f = poleSeenFrom(step, x, R);
    detect::PointFeature other;
    other.position = {2.0 - x, -1.0};
    other.covariance = R;
    f.points.push_back(other);
    const StepReport report =
        filter.processStep(f, step >= 1 ? Eigen::Vector3d(0.1, 0, 0) : Eigen::Vector3d::Zero());
    std::set<int> recorded;
    for (const auto& a : report.associations)
      if (a.type == results::LandmarkType::Point && !a.initialised) recorded.insert(a.landmarkId);
    std::size_t pointUpdates = 0;
    for (const auto& i : report.innovations)
      if (i.type == results::LandmarkType::Point) ++pointUpdates, updates[i.landmarkId].push_back(i.step);
    EXPECT_LE(pointUpdates, 1u) << "step " << step;
    if (step >= 4) { EXPECT_EQ(recorded.size(), 2u) << "step " << step; }
  }
  ASSERT_EQ(updates.size(), 2u);
  for (const auto& [id, steps] : updates)
    for (std::size_t k = 1; k < steps.size(); ++k)
      EXPECT_GE(0.1 * double(steps[k] - steps[k - 1]), 0.35 - 1e-9) << "landmark " << id;
}

TEST(SlamEkfFilter, LineUpdatesWithinTheCorrelationTravelCountAsOneSighting)
{
  // The same mechanism for lines (line_correlation_travel_m): a robot driving 0.15 m a step
  // along the wall y = -1 sees it every step. Within 0.5 m of travel lie the updates 0.15,
  // 0.30 and 0.45 m back (0.60 m is outside), so the n-th update uses min(n, 4) x R; with the
  // inflation off (0) every update uses R. The first update is the same in both runs, so the
  // second meets the same state covariance P: its innovation covariance H P H^T + n R differs
  // between the runs by exactly (2 - 1) R. The smoother is given R for every line sighting
  // (line errors are independent, tools/line_errors.py), whatever the filter used.
  const Eigen::Matrix2d R = Eigen::Vector2d(1e-4, 1e-4).asDiagonal();
  std::map<double, std::vector<Eigen::Vector2d>> bounds;
  for (const double correlationTravel : {0.5, 0.0})
  {
    SlamOptions options = featureStreamOptions();
    options.lineCorrelationTravelM = correlationTravel;
    options.usePoints = false;
    EkfSlamFilter filter(options, OdometryNoiseModel{});
    filter.start(Pose2(0, 0, 0));
    std::size_t recorded = 0;
    for (std::size_t step = 0; step < 10; ++step)
    {
      const StepReport report = filter.processStep(
          wallBelowSeen(step, 1.0), step == 0 ? Eigen::Vector3d::Zero() : Eigen::Vector3d(0.15, 0, 0));
      for (const auto& a : report.associations)
        if (a.type == results::LandmarkType::Line && !a.initialised)
        {
          EXPECT_NEAR((a.covariance - R).norm(), 0.0, 1e-15) << "step " << step;
          ++recorded;
        }
      for (const auto& i : report.innovations)
        if (i.type == results::LandmarkType::Line) bounds[correlationTravel].push_back(i.bound2Sigma);
    }
    // Sightings before the wall is confirmed and initialised update nothing.
    ASSERT_GE(recorded, 6u);
  }
  ASSERT_GE(bounds[0.5].size(), 2u);
  const auto variance = [](const Eigen::Vector2d& bound2Sigma) {
    return Eigen::Vector2d(bound2Sigma.cwiseProduct(bound2Sigma) / 4);
  };
  EXPECT_NEAR((variance(bounds[0.5][0]) - variance(bounds[0.0][0])).norm(), 0.0, 1e-15);
  EXPECT_NEAR((variance(bounds[0.5][1]) - variance(bounds[0.0][1]) - R.diagonal()).norm(), 0.0,
              1e-12);
}

namespace
{
/// Options for a stream of exact point features (no readings, no lines, no TBF window behind
/// them, so no correlation inflation), at most `maxPointUpdates` a step: the calibration
/// states' tests below.
SlamOptions exactPointFeatures(int maxPointUpdates)
{
  SlamOptions options;
  options.pointUpdates = PointUpdates::Features;
  options.pointCorrelationTravelM = 0;
  options.maxPointUpdatesPerStep = maxPointUpdates;
  options.useLines = false;
  return options;
}
}  // namespace

TEST(SlamEkfFilter, EstimatesTheScaleErrorOfTheOdometrysTurns)
{
  // A robot turning on the spot among four poles 2 m away; its odometry reports every true
  // turn of 0.1 rad as 0.105 (a wheelbase 5 % short), the scenario's kind of error. The
  // filter models true turn = reported x (1 + s), so s must converge to 1/1.05 - 1 = -0.0476,
  // well inside its prior (sigma 0.1 here), and the heading stay right after 20 rad of turning
  // (uncorrected, the scale error alone would be 1 rad off).
  SlamOptions options = exactPointFeatures(4);
  options.initialSigmaTurnScale = 0.1;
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

TEST(SlamEkfFilter, EstimatesTheOdometrysHeadingDriftPerMetreAndKeepsItInTheDark)
{
  // A robot drives 10 m "straight" between two rows of poles (y = +-2, one every metre), its
  // odometry reporting 0.1 m forward and no turn every step, while unequal wheels truly turn
  // it by c = 0.003 rad per metre (the true heading after x metres is c x). The filter models
  // a forward increment dx as turning the robot by c dx, so c must converge to 0.003. Then the
  // robot drives 5 m more seeing nothing: with c learned the dead-reckoned heading stays
  // right, with c held at 0 (sigma 1e-9) the curve of those 5 m, 0.015 rad = 0.86 degrees,
  // is missed on top of whatever the poles left.
  const double trueDrift = 0.003;
  std::vector<Eigen::Vector2d> poles;
  for (int i = 0; i <= 12; ++i)
    for (const double y : {-2.0, 2.0}) poles.emplace_back(double(i), y);
  for (const double sigma : {0.01, 1e-9})
  {
    SlamOptions options = exactPointFeatures(8);
    options.initialSigmaHeadingDrift = sigma;
    EkfSlamFilter filter(options, OdometryNoiseModel{});
    filter.start(Pose2(0, 0, 0));
    Eigen::Vector2d position(0, 0);
    double heading = 0;
    for (std::size_t step = 0; step <= 150; ++step)
    {
      if (step > 0)
      {
        position += 0.1 * Eigen::Vector2d(std::cos(heading), std::sin(heading));
        heading += trueDrift * 0.1;
      }
      detect::StepFeatures f;
      f.step = step;
      f.time = 0.1 * double(step);
      if (step <= 100)
        for (const auto& p : poles)
        {
          const Eigen::Vector2d inRobot = Eigen::Rotation2Dd(-heading) * (p - position);
          if (inRobot.norm() > 3.0) continue;
          detect::PointFeature feature;
          feature.position = {inRobot.x(), inRobot.y()};
          feature.covariance = 1e-4 * Eigen::Matrix2d::Identity();
          f.points.push_back(feature);
        }
      filter.processStep(f, Eigen::Vector3d(step == 0 ? 0.0 : 0.1, 0, 0));
    }
    const double headingError = std::abs(angleDifference(filter.robotPose().phi, heading));
    if (sigma > 1e-6)
    {
      EXPECT_NEAR(filter.headingDrift(), trueDrift, 3 * filter.headingDriftSigma());
      EXPECT_NEAR(filter.headingDrift(), trueDrift, 3e-4);
      EXPECT_LT(filter.headingDriftSigma(), 0.2 * sigma);  // learnt, not left at the prior
      EXPECT_LT(headingError, degToRad(0.1));
    }
    else
    {
      EXPECT_NEAR(filter.headingDrift(), 0.0, 1e-8);
      EXPECT_GT(headingError, degToRad(0.5));
    }
  }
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
      const Eigen::Vector3d increment(step == 0 ? 0.0 : 0.1, step == 15 ? 0.15 : 0.0, 0.0);
      filter.processStep(wallBelowSeen(step, 0.2), increment);
    }
    std::size_t lines = 0;
    for (const auto& l : filter.landmarks()) lines += l.type == results::LandmarkType::Line;
    EXPECT_EQ(lines, retraceGate > 0 ? 1u : 2u) << "retrace gate " << retraceGate;
  }
}

TEST(SlamEkfFilter, AnAmbiguousWallPieceGrowsTheLineItRetracesSoNoDuplicateStarts)
{
  // The robot drives along the wall y = -1 (0.1 m steps, exact odometry apart from one false
  // 0.03 m sideways jump at step 15), seeing it every step as a line 1 m away (rho sigma 1 cm)
  // with the segment of its feet, x = -+0.2 m in the robot frame. After the jump the wall is
  // predicted 1.03 m away: innovation 0.03 m against a sigma of about 1.05 cm, a squared
  // distance of about 8, outside the 95 % gate (5.99) but inside the new-landmark gate (99.9 %,
  // 13.8): every later piece is ambiguous, updates nothing and starts nothing. Without
  // retrace_ambiguous_lines the line's extent stays where the last paired piece ended (x = 1.6,
  // the step-14 piece); once the robot is more than line_extent_gap_m (1 m) past it, at x > 2.8,
  // the pieces may no longer pair with the line, are no longer ambiguous, fail the retrace test
  // (which needs the gap) and confirm a second line (three sightings). With it each ambiguous
  // piece retraces the line (0.03 m off, within the 0.25 m retrace gate) and grows its extent
  // to the last piece's end, x = 4.4 + 0.2: one line.
  for (const bool retraceAmbiguous : {true, false})
  {
    SlamOptions options = featureStreamOptions();
    options.retraceAmbiguousLines = retraceAmbiguous;
    options.lineExtentGapM = 1.0;  // the gap of the arithmetic above
    options.usePoints = false;
    options.localMatch = false;  // the step's own association only
    // Each sighting with its own 1 cm (the gate arithmetic above): inflated by the updates of
    // the last 0.5 m, the jump's innovation would lie inside the 95 % gate.
    options.lineCorrelationTravelM = 0;
    // Nearly exact odometry (as it is, apart from the jump), so that the robot's sigma stays
    // far below the wall's 1 cm and the innovation stays in the ambiguous band.
    OdometryNoiseModel odometry;
    odometry.growth = OdometryNoiseGrowth::Linear;  // per 0.1 m step, as the arithmetic above
    odometry.sigmaXyPerM = odometry.sigmaThetaPerM = odometry.sigmaThetaPerRad = 1e-4;
    odometry.sigmaXyPerRad = 0, odometry.sigmaXyMin = 3e-5, odometry.sigmaThetaMin = 1e-4;
    EkfSlamFilter filter(options, odometry);
    filter.start(Pose2(0, 0, 0));
    for (std::size_t step = 0; step <= 45; ++step)
    {
      filter.processStep(wallBelowSeen(step, 0.2),
                         Eigen::Vector3d(step == 0 ? 0.0 : 0.1, step == 15 ? 0.03 : 0.0, 0.0));
    }
    std::vector<results::Landmark> lines;
    for (const auto& l : filter.landmarks())
      if (l.type == results::LandmarkType::Line) lines.push_back(l);
    ASSERT_EQ(lines.size(), retraceAmbiguous ? 1u : 2u) << "retrace_ambiguous_lines " << retraceAmbiguous;
    const auto& extent = *lines[0].extent;
    // The first line's far end: the last piece's (robot at x = 4.5, its estimate 0.03 m off
    // sideways only) with it, the step-14 piece's without it; projected onto the estimated
    // line, whose angle is off by microradians.
    EXPECT_NEAR(std::max(extent[0].x, extent[1].x), retraceAmbiguous ? 4.7 : 1.6, 1e-5)
        << "retrace_ambiguous_lines " << retraceAmbiguous;
  }
}

TEST(SlamEkfFilter, ALineExtentIsTheUnionOfItsSightingsAndRepeatsDoNotGrowIt)
{
  // The robot drives along the wall y = -1 from x = 0 to x = 1 (0.1 m steps, exact odometry),
  // then stands at x = 1 for 30 steps; every step it sees the wall as a triplet line whose
  // segment is its feet, x = -+0.1265 in the robot frame (LineDetector's extent: the 16-ring's
  // outer feet 0.2 sin 22.5 deg = 0.0765 m plus the 0.05 m margin). The landmark's extent is
  // the union of the sightings' segments, x from -0.1265 to 1.1265 (world), and the 30
  // sightings from one place leave it as it was: an extent grows only where the wall was seen.
  SlamOptions options;
  options.usePoints = false;
  EkfSlamFilter filter(options, OdometryNoiseModel{});
  filter.start(Pose2(0, 0, 0));
  const double half = 0.2 * std::sin(degToRad(22.5)) + 0.05;
  auto sighting = [&](std::size_t step) { return wallBelowSeen(step, half); };
  auto extentX = [&]() {
    std::vector<std::array<double, 2>> out;
    for (const auto& l : filter.landmarks())
      if (l.type == results::LandmarkType::Line && l.extent)
        out.push_back({std::min((*l.extent)[0].x, (*l.extent)[1].x),
                       std::max((*l.extent)[0].x, (*l.extent)[1].x)});
    return out;
  };
  std::size_t step = 0;
  for (; step <= 10; ++step)
    filter.processStep(sighting(step), Eigen::Vector3d(step == 0 ? 0.0 : 0.1, 0, 0));
  const auto driven = extentX();
  ASSERT_EQ(driven.size(), 1u);
  EXPECT_NEAR(driven[0][0], -half, 1e-6);
  EXPECT_NEAR(driven[0][1], 1.0 + half, 1e-6);
  for (; step <= 40; ++step) filter.processStep(sighting(step), Eigen::Vector3d::Zero());
  const auto stood = extentX();
  ASSERT_EQ(stood.size(), 1u);
  EXPECT_NEAR(stood[0][0], driven[0][0], 1e-9);
  EXPECT_NEAR(stood[0][1], driven[0][1], 1e-9);
}

// The map frame is fixed by the start pose only: no sighting of landmarks from the robot can
// tell where the whole scene (robot and map) is in the world or which way it faces. So with an
// uncertain start the robot's heading sigma can never fall below the start's heading sigma, nor
// its x and y sigmas below the start's (information along the unobservable directions N, a
// rotation and two translations of everything, stays at the start's: var(theta) >=
// 1 / (N^T P^-1 N) = sigma_theta0^2). The standard EKF linearises at estimates that change
// between steps, its linearised system loses those directions and the sigmas fall below the
// start's (spurious information, the known EKF-SLAM inconsistency); first-estimates Jacobians
// keep them (Huang, Mourikis and Roumeliotis 2008), and so do the observability-constrained
// ones (Huang et al. 2010: the current estimate's Jacobians, projected so that they vanish on N).
TEST(SlamEkfFilter, ConsistentJacobiansGainNoInformationAboutTheUnobservableStart)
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
  for (const JacobianPoint consistent : {JacobianPoint::FirstEstimates, JacobianPoint::ObservabilityConstrained})
  {
    const Eigen::Vector3d sigmas = smallestSigmas(consistent);
    const std::string name(toString(consistent, kJacobianPointNames));
    EXPECT_GE(sigmas.x(), 0.2 * (1 - 1e-6)) << name;
    EXPECT_GE(sigmas.y(), 0.2 * (1 - 1e-6)) << name;
    EXPECT_GE(sigmas.z(), degToRad(5.0) * (1 - 1e-6)) << name;
  }
  // The standard EKF does gain that spurious information.
  const Eigen::Vector3d standard = smallestSigmas(JacobianPoint::Current);
  EXPECT_LT(standard.z(), degToRad(5.0) * 0.99) << standard.transpose();
}

namespace
{
/// A point feature of the world point `p` seen (noise-free) from the true pose `robot`.
detect::PointFeature pointSeen(const Eigen::Vector2d& p, const Pose2& robot, double sigma)
{
  const Eigen::Vector2d local =
      Eigen::Rotation2Dd(-robot.phi) * (p - Eigen::Vector2d(robot.x, robot.y));
  detect::PointFeature f;
  f.position = {local.x(), local.y()};
  f.covariance = sigma * sigma * Eigen::Matrix2d::Identity();
  return f;
}

results::Landmark pointLandmark(double x, double y, double sigma)
{
  results::Landmark l;
  l.type = results::LandmarkType::Point;
  l.params = {x, y};
  l.covariance = sigma * sigma * Eigen::Matrix2d::Identity();
  return l;
}
}  // namespace

TEST(SlamEkfFilter, DuplicateMergeFusesACompatiblePairAndKeepsDistinctOnes)
{
  // Four point landmarks of a saved map, independent of each other and of the robot:
  //  A (2, 0), sigma 0.04, and B (2.06, 0.03), sigma 0.08: their difference (0.06, 0.03)
  //    has covariance (0.04^2 + 0.08^2) I, squared distance 0.0045 / 0.008 = 0.56, far
  //    inside the 0.99 gate (9.21): one landmark mapped twice. Fusing two independent
  //    Gaussians gives the information-weighted mean, weights 1/0.04^2 : 1/0.08^2 = 4 : 1,
  //    so (2 + 0.2 x 0.06, 0.2 x 0.03) = (2.012, 0.006), and variance
  //    (1/0.04^2 + 1/0.08^2)^-1 = 0.00128 per axis.
  //  C (5, 0) and D (5.5, 0), sigma 0.05: squared distance 0.25 / 0.005 = 50, two things.
  //  E (0, 2) and F (0.08, 2), sigma 0.1: squared distance 0.32, compatible, but one step sees
  //    both: two things, never merged.
  SlamOptions options;
  options.useLines = false;
  options.localMatch = false;
  options.mergeDuplicates = false;  // merged below, by hand, once
  EkfSlamFilter filter(options, OdometryNoiseModel{});
  filter.start(Pose2(0, 0, 0));
  filter.addMap({pointLandmark(2, 0, 0.04), pointLandmark(2.06, 0.03, 0.08), pointLandmark(5, 0, 0.05),
                 pointLandmark(5.5, 0, 0.05), pointLandmark(0, 2, 0.1), pointLandmark(0.08, 2, 0.1)},
                false);
  detect::StepFeatures f;
  f.step = 0;
  f.points = {pointSeen({0, 2}, Pose2(0, 0, 0), 0.01), pointSeen({0.08, 2}, Pose2(0, 0, 0), 0.01)};
  const StepReport report = filter.processStep(f, Eigen::Vector3d::Zero());
  ASSERT_EQ(report.pointsPaired, 2u);  // E and F both paired in step 0

  const auto merges = filter.mergeDuplicatesNow();
  ASSERT_EQ(merges.size(), 1u);
  EXPECT_EQ(merges[0].absorbedId, 1);  // B, the younger, into A
  EXPECT_EQ(merges[0].intoId, 0);
  const auto map = filter.landmarks();
  ASSERT_EQ(map.size(), 5u);
  EXPECT_EQ(map[0].id, 0);
  EXPECT_EQ(map[1].id, 2);  // ids stay those of creation
  EXPECT_NEAR(map[0].params.x(), 2.012, 1e-9);
  EXPECT_NEAR(map[0].params.y(), 0.006, 1e-9);
  EXPECT_NEAR(map[0].covariance(0, 0), 0.00128, 1e-9);
  EXPECT_NEAR(map[0].covariance(1, 1), 0.00128, 1e-9);
  EXPECT_NEAR(map[0].covariance(0, 1), 0.0, 1e-12);
  // C and D untouched.
  EXPECT_NEAR(map[1].params.x(), 5.0, 1e-12);
  EXPECT_NEAR(map[2].params.x(), 5.5, 1e-12);
  EXPECT_TRUE(filter.mergeDuplicatesNow().empty());  // nothing left to merge
}

TEST(SlamEkfFilter, DuplicateMergeJoinsASurfacePointToTheCylinderItLiesOn)
{
  // A robot at (4, 0) facing -x sees a point at (2.2, 0) in steps 0 and 1 (exact features, 1 cm
  // sigma): a landmark B, its radius not yet fitted, so its state is the surface point seen,
  // seen from +x. Then a saved map adds A: a column of radius 0.2 m centred at (2, 0), 1 cm
  // sigma (office: the column mapped from the south as a cylinder, and from the north as a
  // point on its surface). A's surface point facing B's views is (2, 0) + 0.2 (1, 0) = B, so
  // the merge constraint is exactly 0 and they merge. A survives, though younger: a centre with
  // its radius stands for a surface point, not the other way round; B's exact agreement leaves
  // A's centre where it was and makes it surer. Compared as points (point_model = point) the
  // two are 0.2 m apart, about 15 of their sigmas: two things.
  const auto run = [](PointModel model) {
    SlamOptions options;
    options.useLines = false;
    options.localMatch = false;
    options.mergeDuplicates = false;  // merged below, by hand, once
    options.pointModel = model;
    auto filter = std::make_unique<EkfSlamFilter>(options, OdometryNoiseModel{});
    const Pose2 robot(4, 0, kPi);
    filter->start(robot);
    for (std::size_t step = 0; step < 5; ++step)
    {
      detect::StepFeatures f;
      f.step = step;
      f.time = 0.1 * double(step);
      f.points = {pointSeen({2.2, 0}, robot, 0.01)};
      filter->processStep(f, Eigen::Vector3d::Zero());
    }
    EXPECT_EQ(filter->landmarkCount(), 1u);
    results::Landmark column = pointLandmark(2, 0, 0.01);
    column.radius = 0.2;
    filter->addMap({column}, false);
    return filter;
  };
  const auto cylinders = run(PointModel::Cylinder);
  const auto merges = cylinders->mergeDuplicatesNow();
  ASSERT_EQ(merges.size(), 1u);
  EXPECT_EQ(merges[0].absorbedId, 0);  // B, the surface point
  EXPECT_EQ(merges[0].intoId, 1);      // into A, the column
  const auto map = cylinders->landmarks();
  ASSERT_EQ(map.size(), 1u);
  EXPECT_EQ(map[0].id, 1);
  EXPECT_NEAR(map[0].radius, 0.2, 1e-12);
  EXPECT_NEAR(map[0].params.x(), 2.0, 1e-9);
  EXPECT_NEAR(map[0].params.y(), 0.0, 1e-9);
  EXPECT_LT(map[0].covariance(0, 0), 0.01 * 0.01);
  EXPECT_LT(map[0].covariance(1, 1), 0.01 * 0.01);
  EXPECT_TRUE(run(PointModel::Point)->mergeDuplicatesNow().empty());
}

namespace
{
/// The wall x cos(alpha) + y sin(alpha) = rho seen over 2 m around its foot point.
results::Landmark lineLandmark(double rho, double alpha, double sigma)
{
  results::Landmark l;
  l.type = results::LandmarkType::Line;
  l.params = {rho, alpha};
  l.covariance = sigma * sigma * Eigen::Matrix2d::Identity();
  const Eigen::Vector2d foot = rho * Eigen::Vector2d(std::cos(alpha), std::sin(alpha));
  const Eigen::Vector2d along(-std::sin(alpha), std::cos(alpha));
  l.extent = std::array<Point2, 2>{Point2((foot - along).x(), (foot - along).y()),
                                   Point2((foot + along).x(), (foot + along).y())};
  return l;
}

/// The wall y = rho (alpha pi/2) seen from x = fromX to x = toX.
results::Landmark wallAlongX(double rho, double fromX, double toX, double sigma)
{
  results::Landmark l = lineLandmark(rho, kPi / 2, sigma);
  l.extent = std::array<Point2, 2>{Point2(fromX, rho), Point2(toX, rho)};
  return l;
}

/// A filter started at the origin on `map` (not frozen), for merges run by hand
/// (mergeDuplicatesNow): no automatic merge, no local-map match; lines merge across gaps of
/// up to `mergeLineGapM` between their extents.
std::unique_ptr<EkfSlamFilter> filterForHandMerges(const std::vector<results::Landmark>& map,
                                                   double mergeLineGapM = SlamOptions{}.mergeLineGapM)
{
  SlamOptions options;
  options.localMatch = false;
  options.mergeDuplicates = false;
  options.mergeLineGapM = mergeLineGapM;
  auto filter = std::make_unique<EkfSlamFilter>(options, OdometryNoiseModel{});
  filter->start(Pose2(0, 0, 0));
  filter->addMap(map, false);
  return filter;
}
}  // namespace

TEST(SlamEkfFilter, DuplicateMergeLeavesTheLandmarksAfterTheAbsorbedOneAsTheyWere)
{
  // A and B are the compatible pair of the test above (B, the second, is absorbed); then a
  // wall L and a point C at (1, 5), all independent of each other and of the robot. The merge
  // moves only what is correlated with A - B, i.e. A: L and C keep their values exactly, and
  // C's y = 5 is a coordinate, not an angle to wrap into (-pi, pi]. (The merge used to
  // normalise the shrunk state by the landmark list from before the removal: the slot of
  // landmark 2 (now C) was wrapped as landmark 2 of the old list, the wall, giving C a y of
  // 5 - 2 pi = -1.28.)
  const auto owned = filterForHandMerges({pointLandmark(2, 0, 0.04), pointLandmark(2.06, 0.03, 0.08),
                                          lineLandmark(3, 0.5, 0.05), pointLandmark(1, 5, 0.05)});
  EkfSlamFilter& filter = *owned;
  ASSERT_EQ(filter.mergeDuplicatesNow().size(), 1u);
  const auto map = filter.landmarks();
  ASSERT_EQ(map.size(), 3u);
  EXPECT_EQ(filter.stateVector().size(), 6 + 2 * 3);  // the vehicle's 6 and 2 per landmark
  EXPECT_EQ(map[1].type, results::LandmarkType::Line);
  EXPECT_NEAR(map[1].params.x(), 3.0, 1e-12);
  EXPECT_NEAR(map[1].params.y(), 0.5, 1e-12);
  EXPECT_EQ(map[2].type, results::LandmarkType::Point);
  EXPECT_NEAR(map[2].params.x(), 1.0, 1e-12);
  EXPECT_NEAR(map[2].params.y(), 5.0, 1e-12);
}

TEST(SlamEkfFilter, DuplicateMergeJoinsAWallWrittenWithTheOtherSignOfRho)
{
  // One wall along the map's x axis, mapped twice: A as y = 0.02 (rho 0.02, alpha pi/2) and B
  // as y = -0.01 written (rho 0.01, alpha -pi/2), each with sigma 1 cm and 0.01 rad, their
  // seen segments overlapping (x from -1 to 1). (rho, alpha) and (-rho, alpha + pi) are one
  // line: in A's writing B is (-0.01, pi/2), 3 cm from A, squared distance 0.03^2 / 2e-4 = 4.5,
  // inside the 99 % gate of 9.21, so they merge. With equal covariances the fused wall is their
  // mean in A's writing, rho 0.005 and alpha pi/2, with half the variance (5e-5). (Compared as
  // written, their normals are pi apart and the merge test used to reject them as facing
  // opposite ways: a wall through the map origin was kept twice.)
  const auto owned = filterForHandMerges({lineLandmark(0.02, kPi / 2, 0.01), lineLandmark(0.01, -kPi / 2, 0.01)});
  EkfSlamFilter& filter = *owned;
  ASSERT_EQ(filter.mergeDuplicatesNow().size(), 1u);
  const auto map = filter.landmarks();
  ASSERT_EQ(map.size(), 1u);
  EXPECT_NEAR(map[0].params.x(), 0.005, 1e-9);
  EXPECT_NEAR(map[0].params.y(), kPi / 2, 1e-9);
  EXPECT_NEAR(map[0].covariance(0, 0), 5e-5, 1e-12);
  EXPECT_NEAR(map[0].covariance(1, 1), 5e-5, 1e-12);
}

TEST(SlamEkfFilter, DuplicateMergeJoinsCollinearPiecesAcrossADoorAndNothingElse)
{
  // A corridor wall y = 2 mapped in pieces (sigma 1 cm in rho and 0.01 rad in alpha each,
  // independent of each other and of the robot):
  //  A: y = 2, seen from x = 0 to 3;
  //  B: y = 2.01, seen from x = 4.2 to 7: the piece after a 0.9 m door (the feet of the motion
  //     lines either side of a door are 1.15-1.2 m apart on pioneer_office). Their difference
  //     (0.01, 0) has covariance 2e-4 I: squared distance 0.5, inside the 99 % gate (9.21);
  //     the gap between their extents along the line is 1.2 m.
  //  C: y = 2.3 over x = 0 to 3: the parallel wall 0.3 m off (a recess back, a desk front):
  //     squared distance 0.09 / 2e-4 = 450 to A, never one wall.
  //  D: y = 2 from x = 9.5 to 12: collinear, but 2.5 m beyond B's end (6.5 m beyond A's):
  //     another room's wall on the same line, kept apart.
  // With merge_line_gap_m = 2 exactly B joins A: the fused wall is their mean, y = 2.005
  // (equal covariances), variance 5e-5 in each component, and its extent the union x = 0 to 7
  // on the fused line. With the default 1 m (the old rule, line_extent_gap_m) nothing merges.
  const std::vector<results::Landmark> map{wallAlongX(2.0, 0, 3, 0.01), wallAlongX(2.01, 4.2, 7, 0.01),
                                           wallAlongX(2.3, 0, 3, 0.01), wallAlongX(2.0, 9.5, 12, 0.01)};
  EXPECT_TRUE(filterForHandMerges(map, 1.0)->mergeDuplicatesNow().empty());

  const auto owned = filterForHandMerges(map, 2.0);
  EkfSlamFilter& filter = *owned;
  const auto merges = filter.mergeDuplicatesNow();
  ASSERT_EQ(merges.size(), 1u);
  EXPECT_EQ(merges[0].absorbedId, 1);  // B into A
  EXPECT_EQ(merges[0].intoId, 0);
  const auto landmarks = filter.landmarks();
  ASSERT_EQ(landmarks.size(), 3u);
  EXPECT_NEAR(landmarks[0].params.x(), 2.005, 1e-9);
  EXPECT_NEAR(landmarks[0].params.y(), kPi / 2, 1e-9);
  EXPECT_NEAR(landmarks[0].covariance(0, 0), 5e-5, 1e-12);
  EXPECT_NEAR(landmarks[0].covariance(1, 1), 5e-5, 1e-12);
  ASSERT_TRUE(landmarks[0].extent.has_value());
  const auto& ends = *landmarks[0].extent;
  EXPECT_NEAR(std::min(ends[0].x, ends[1].x), 0.0, 1e-9);
  EXPECT_NEAR(std::max(ends[0].x, ends[1].x), 7.0, 1e-9);
  EXPECT_NEAR(ends[0].y, 2.005, 1e-9);
  EXPECT_NEAR(ends[1].y, 2.005, 1e-9);
  // C and D as they were.
  EXPECT_NEAR(landmarks[1].params.x(), 2.3, 1e-12);
  EXPECT_NEAR(landmarks[2].params.x(), 2.0, 1e-12);
  EXPECT_TRUE(filter.mergeDuplicatesNow().empty());  // D stays 2.5 m beyond the grown extent
}

TEST(SlamEkfFilter, TheFinalMergePassJoinsAcrossTheDoorTheRunningMergeLeftApart)
{
  // The door pair of the test above (A: y = 2 over x 0-3, B: y = 2.01 over x 4.2-7, squared
  // distance 0.5, a 1.2 m gap) and the parallel wall C (y = 2.3). The merge while the filter
  // runs keeps merge_line_gap_m = 1: B stays apart. SlamRun::finish, after the last step, runs
  // one more pass with final_merge_line_gap_m = 2: B joins A (fused y = 2.005), recorded with
  // the last step in the run's merges; C stays. With final_merge_line_gap_m = 0 (the default)
  // finish merges nothing.
  const std::vector<results::Landmark> map{wallAlongX(2.0, 0, 3, 0.01), wallAlongX(2.01, 4.2, 7, 0.01),
                                           wallAlongX(2.3, 0, 3, 0.01)};
  for (const double finalGap : {0.0, 2.0})
  {
    SlamOptions options;
    options.localMatch = false;
    options.mergeDuplicates = true;
    options.mergeCheckEverySteps = 1;  // the running merge looks at every step
    options.mergeLineGapM = 1.0;
    options.finalMergeLineGapM = finalGap;
    SlamRun run(options, OdometryNoiseModel{});
    run.startFromMap(map, false);
    detect::StepFeatures f;  // two steps standing at the origin, seeing nothing
    for (std::size_t step = 0; step < 2; ++step)
    {
      f.step = step;
      f.time = double(step);
      EXPECT_TRUE(run.process(f).merges.empty());
    }
    const auto merges = run.finish();
    if (finalGap == 0.0)
    {
      EXPECT_TRUE(merges.empty());
      EXPECT_EQ(run.map().size(), 3u);
      continue;
    }
    ASSERT_EQ(merges.size(), 1u);
    EXPECT_EQ(merges[0].absorbedId, 1);
    EXPECT_EQ(merges[0].intoId, 0);
    EXPECT_EQ(merges[0].step, 1u);  // the last step
    ASSERT_EQ(run.merges().size(), 1u);
    const auto landmarks = run.map();
    ASSERT_EQ(landmarks.size(), 2u);
    EXPECT_NEAR(landmarks[0].params.x(), 2.005, 1e-9);
    EXPECT_NEAR(landmarks[1].params.x(), 2.3, 1e-12);
    EXPECT_THROW(run.finish(), std::logic_error);
  }
}

TEST(SlamEkfFilter, DuplicateMergeDownToMrptsInPlaceVectorSizeKeepsTheStateAndCovarianceInStep)
{
  // The pioneer_corridor failure (window_size 26: "the covariance does not match the state
  // size" at step 629): a merge shrinking the state from 17 entries (the vehicle's 5 then and
  // 6 landmarks) to 15, the last landmark a wall. The old normalisation, run before the
  // landmark list dropped the absorbed one, wrapped the wall's "angle" at entry 16, past the
  // end of the 15 entries; MRPT's CVectorDynamic stores up to 16 entries in place, followed by
  // its size, which the wrap set to 0. (Found with the vehicle's 4 entries, 18 -> 16; with
  // today's 6, 18 -> 16 again: the wall's angle one past the end of the in-place storage.)
  // Landmarks: the compatible pair A, B of the tests above, three points far apart (squared
  // distances >= 50 at sigma 0.05: never merged) and a wall.
  SlamOptions options;
  options.localMatch = false;
  options.mergeDuplicates = true;
  options.mergeCheckEverySteps = 1;  // the merge runs at the end of the step below
  EkfSlamFilter filter(options, OdometryNoiseModel{});
  filter.start(Pose2(0, 0, 0));
  filter.addMap({pointLandmark(2, 0, 0.04), pointLandmark(2.06, 0.03, 0.08), pointLandmark(5, 0, 0.05),
                 pointLandmark(5.5, 0, 0.05), pointLandmark(0, -3, 0.05),
                 lineLandmark(4, 1.0, 0.05)},
                false);
  ASSERT_EQ(filter.stateVector().size(), 18);
  detect::StepFeatures nothingSeen;
  StepReport report;
  ASSERT_NO_THROW(report = filter.processStep(nothingSeen, Eigen::Vector3d::Zero()));
  ASSERT_EQ(report.merges.size(), 1u);
  EXPECT_EQ(report.merges[0].absorbedId, 1);
  ASSERT_EQ(filter.stateVector().size(), 16);
  EXPECT_EQ(filter.stateCovariance().rows(), 16);
  const auto map = filter.landmarks();
  ASSERT_EQ(map.size(), 5u);
  EXPECT_EQ(map[4].type, results::LandmarkType::Line);
  EXPECT_NEAR(map[4].params.x(), 4.0, 1e-12);
  EXPECT_NEAR(map[4].params.y(), 1.0, 1e-12);
  // The next step runs on the consistent state (the divergence guard checks it again).
  nothingSeen.step = 1;
  EXPECT_NO_THROW(filter.processStep(nothingSeen, Eigen::Vector3d::Zero()));
}

TEST(SlamEkfFilter, LocalMapMatchRecognisesADriftedReturn)
{
  // The robot drives 6 m along a row of three poles (1, 1), (2, -1), (3, 1), seeing those
  // within 2.5 m, turns round and drives back to x = 1. The odometry reports the turn 10
  // degrees too large, far beyond its model (sigma 0.01 rad per rad, 1.8 degrees for the
  // half turn): on the way back the estimate's heading is 10 degrees off and the poles
  // appear up to about 0.6 m from where they were mapped, outside the association gate.
  // Without the local-map match the sightings of the return are new landmarks, and the pose
  // is never corrected; with it (the gate's robot covariance widened by 0.3 m and 5 degrees,
  // a return because the poles were last seen more than 1 m of travel ago) the return is
  // recognised: three landmarks, and the heading pulled back towards the truth.
  const std::vector<Eigen::Vector2d> poles = {{1, 1}, {2, -1}, {3, 1}};
  struct Outcome
  {
    std::size_t landmarks = 0;
    double headingErrorDeg = 0;
    std::size_t localMatches = 0;
  };
  const auto drive = [&](bool localMatch) {
    SlamOptions options;
    options.useLines = false;
    options.pointUpdates = PointUpdates::Features;  // a feature stream, no readings
    options.localMatch = localMatch;
    options.localMatchRevisitTravelM = 1.0;
    options.mergeDuplicates = false;
    OdometryNoiseModel odometry;
    odometry.growth = OdometryNoiseGrowth::Linear;
    odometry.sigmaXyPerM = 0.01;
    odometry.sigmaXyPerRad = 0.0;
    odometry.sigmaThetaPerM = 0.002;
    odometry.sigmaThetaPerRad = 0.01;
    odometry.sigmaXyMin = 3e-5, odometry.sigmaThetaMin = 1e-4;
    EkfSlamFilter filter(options, odometry);
    filter.start(Pose2(0, 0, 0));
    Pose2 truth(0, 0, 0);
    std::size_t step = 0;
    const auto see = [&](const Eigen::Vector3d& reported) {
      detect::StepFeatures f;
      f.step = step;
      f.time = 0.1 * double(step++);
      for (const auto& p : poles)
        if ((p - Eigen::Vector2d(truth.x, truth.y)).norm() < 2.5) f.points.push_back(pointSeen(p, truth, 0.02));
      filter.processStep(f, reported);
    };
    see(Eigen::Vector3d::Zero());
    for (int k = 0; k < 60; ++k) truth.x += 0.1, see({0.1, 0, 0});
    const double turn = kPi / 6;  // six steps of 30 degrees, each reported 10/6 degrees larger
    for (int k = 0; k < 6; ++k) truth.phi += turn, see({0, 0, turn + degToRad(10.0 / 6)});
    for (int k = 0; k < 50; ++k) truth.x -= 0.1, see({0.1, 0, 0});
    return Outcome{filter.landmarkCount(),
                   std::abs(radToDeg(angleDifference(filter.robotPose().phi, truth.phi))),
                   filter.localMatches()};
  };
  const Outcome without = drive(false), with = drive(true);
  EXPECT_GT(without.landmarks, 3u);
  EXPECT_GT(without.headingErrorDeg, 8.0);
  EXPECT_EQ(with.landmarks, 3u);
  EXPECT_GE(with.localMatches, 1u);
  EXPECT_LT(with.headingErrorDeg, 3.0);
}

namespace
{
/// The local-match tests' filter over a saved map of points: the paper's points (no radius),
/// fed by point features only, no duplicate merge.
SlamOptions savedPointMapOptions()
{
  SlamOptions options;
  options.useLines = false;
  options.pointModel = PointModel::Point;
  options.pointUpdates = PointUpdates::Features;
  options.mergeDuplicates = false;
  return options;
}
}  // namespace

TEST(SlamEkfFilter, LocalMapMatchDoesNotOfferATentativeCandidateTheStepSightsAgain)
{
  // A saved map (sigma 0.01 m each): A mapped twice, A1 (2, 1) and A2 (2, 1.02), and B
  // (2.7, 1), 0.7 m further along x (two legs of a table, one of them a duplicate). The robot
  // stands at the origin (sigma 1 mm) and sights B 0.12 m short, twice: (2.58, 1) in step 0,
  // (2.58, 1.02) in step 1 (sigma 0.01). The step's gate refuses both against B (0.12 m is
  // 8 sigmas of 0.014). Step 0's widened local match (0.3 m) finds A1, A2 and B compatible
  // with its lone sighting, ambiguous: refused, and the sighting is a tentative candidate
  // (3.7 sigmas, the new-landmark gate, from every landmark). In step 1 the candidate and
  // the step's sighting are one object 2 cm apart. Offered as two measurements they pair
  // with A1 and A2 under one shift of the robot by (-0.58, 0): two pairings, at the
  // unambiguous count (set to 2 here), accepted, and both updates pull A1 and A2 (sigma 0.01
  // against the robot's 0.001) towards the sightings, 0.58 m away: by about half of it.
  // The step's sighting sights the candidate again (within the tentative point gate), so the
  // candidate stays out: the lone sighting is ambiguous as in step 0, no match, nothing moves.
  SlamOptions options = savedPointMapOptions();
  options.localMatchRevisitTravelM = 0;  // every step with an unpaired sighting tries the match
  options.localMatchUnambiguousPairings = 2;
  options.localMatchMinPairings = 1;
  options.confirmations = 3;
  EkfSlamFilter filter(options, OdometryNoiseModel{});
  filter.start(Pose2(0, 0, 0));
  filter.addMap({pointLandmark(2, 1, 0.01), pointLandmark(2, 1.02, 0.01), pointLandmark(2.7, 1, 0.01)}, false);
  for (std::size_t step = 0; step < 2; ++step)
  {
    detect::StepFeatures f;
    f.step = step;
    f.time = 0.1 * double(step);
    f.points = {pointSeen({2.58, step == 0 ? 1.0 : 1.02}, Pose2(0, 0, 0), 0.01)};
    const StepReport report = filter.processStep(f, Eigen::Vector3d::Zero());
    EXPECT_EQ(report.pointsPaired, 0u) << "step " << step;
  }
  EXPECT_EQ(filter.localMatches(), 0u);
  EXPECT_EQ(filter.tentativeLandmarks().candidates().size(), 1u);
  const auto map = filter.landmarks();
  ASSERT_EQ(map.size(), 3u);
  EXPECT_NEAR(map[0].params.x(), 2.0, 1e-9);
  EXPECT_NEAR(map[1].params.x(), 2.0, 1e-9);
  EXPECT_NEAR(map[2].params.x(), 2.7, 1e-9);
  EXPECT_LT(positionError(filter.robotPose(), Pose2(0, 0, 0)), 1e-9);
}

TEST(SlamEkfFilter, LocalMapMatchForAReturnMustRecogniseALandmarkSeenLongAgo)
{
  // A saved map (sigma 0.01 m): C (2, 1) beside the path and D (-2, -2), never seen. The
  // robot drives 0.1 m a step along x (exact odometry) for six steps, sighting C exactly:
  // paired each step, last seen a moment ago. D was last seen (never: at travel 0) 0.6 m
  // of travel ago, past local_match_revisit_travel_m = 0.5: a return, so the step after, in
  // which C is sighted 0.12 m off (8 sigmas of the step's 0.014, refused), tries the match.
  // Widened by 0.3 m, the lone sighting pairs with C alone (D is 4.6 m away): unambiguous,
  // one pairing, more than the step's none. The pairing recognises no return (C was seen in
  // the step before), so with local_match_requires_return it is refused: C and the robot stay
  // where they were; without the rule it is accepted and the 0.12 m innovation pulls C forward
  // and the robot back (together by about 4.5 mm: both are known to millimetres after six
  // updates).
  const auto run = [](bool requiresReturn) {
    SlamOptions options = savedPointMapOptions();
    options.localMatchRevisitTravelM = 0.5;
    options.localMatchRequiresReturn = requiresReturn;
    EkfSlamFilter filter(options, OdometryNoiseModel{});
    filter.start(Pose2(0, 0, 0));
    filter.addMap({pointLandmark(2, 1, 0.01), pointLandmark(-2, -2, 0.01)}, false);
    Pose2 truth(0, 0, 0);
    for (std::size_t step = 0; step <= 6; ++step)
    {
      if (step > 0) truth.x += 0.1;
      detect::StepFeatures f;
      f.step = step;
      f.time = 0.1 * double(step);
      f.points = {pointSeen({step < 6 ? 2.0 : 2.12, 1.0}, truth, 0.01)};
      const StepReport report = filter.processStep(f, step > 0 ? Eigen::Vector3d(0.1, 0, 0) : Eigen::Vector3d::Zero());
      if (step < 6)
      {
        EXPECT_EQ(report.pointsPaired, 1u) << "step " << step;
      }
    }
    // The 0.12 m innovation splits between C and the robot (moved back along x).
    const double pulled = (filter.landmarks()[0].params.x() - 2.0) + (truth.x - filter.robotPose().x);
    return std::pair{pulled, filter.localMatches()};
  };
  const auto [withRule, matchesWithRule] = run(true);
  const auto [withoutRule, matchesWithoutRule] = run(false);
  EXPECT_EQ(matchesWithRule, 0u);
  EXPECT_NEAR(withRule, 0.0, 1e-9);
  EXPECT_EQ(matchesWithoutRule, 1u);
  EXPECT_GT(withoutRule, 0.002);  // the gain's share of 0.12 m: C and the robot are known to mm
}

// ---- Point landmarks updated with raw range readings (point_updates = readings) -------------

namespace
{
/// A forward-looking sonar at the robot's centre with a 30-degree cone (15 degrees each side).
detect::RangeReading forwardReading(double range, double sigma = 0.01)
{
  detect::RangeReading r;
  r.sensor = 0;
  r.range = range;
  r.rangeStd = sigma;
  r.transducer = Pose2(0, 0, 0);
  r.aperture = degToRad(30.0);
  r.minRange = 0.1;
  r.maxRange = 5.0;
  return r;
}

/// The ids of the landmarks the step's readings updated.
SlamOptions readingOptions()
{
  SlamOptions o = featureStreamOptions();  // walls by their line features
  o.pointUpdates = PointUpdates::Readings;
  o.pointRangeStdM = 0;  // a reading weighs by its own sigma alone: the figures below
  return o;
}

std::vector<int> updatedBy(const std::vector<results::Landmark>& map, const std::vector<detect::RangeReading>& readings,
                           const SlamOptions& options = readingOptions())
{
  EkfSlamFilter filter(options, OdometryNoiseModel{});
  filter.start(Pose2(0, 0, 0));
  filter.addMap(map, false);
  detect::StepFeatures f;
  f.readings = readings;
  const StepReport report = filter.processStep(f, Eigen::Vector3d::Zero());
  std::vector<int> ids;
  for (const auto& i : report.innovations)
  {
    EXPECT_EQ(i.components, 1);
    ids.push_back(i.landmarkId);
  }
  EXPECT_EQ(report.pointUpdates, ids.size());
  return ids;
}
}  // namespace

TEST(SlamEkfFilter, ReadingsUpdateAPointJustInsideTheConeAndNotOneJustOutside)
{
  // 2 m ahead, 14.5 and 15.5 degrees off the axis of a 15-degree half-cone: the reading is
  // the exact range of either, only the one inside is hit.
  const double r = 2.0;
  const auto at = [&](double deg) { return pointLandmark(r * std::cos(degToRad(deg)), r * std::sin(degToRad(deg)), 0.02); };
  EXPECT_EQ(updatedBy({at(14.5)}, {forwardReading(r)}), std::vector<int>{0});
  EXPECT_EQ(updatedBy({at(15.5)}, {forwardReading(r)}), std::vector<int>{});
  EXPECT_EQ(updatedBy({at(-14.5)}, {forwardReading(r)}), std::vector<int>{0});
  // A range at the sensor's maximum is no echo; a range far from the landmark fails the gate
  // (sigma_S = sqrt(0.02^2 + 0.01^2) = 0.022 m: 0.2 m is 9 sigma).
  EXPECT_EQ(updatedBy({pointLandmark(2.0, 0, 0.02)}, {forwardReading(5.0)}), std::vector<int>{});
  EXPECT_EQ(updatedBy({pointLandmark(2.0, 0, 0.02)}, {forwardReading(2.2)}), std::vector<int>{});
}

TEST(SlamEkfFilter, AReadingIsGatedByTheReadingGateNotTheFeaturesOne)
{
  // A pole 2 m ahead on the axis, sigma 0.02 m, a reading of sigma 0.01 m, the robot and the
  // range scale known (priors of 1e-7 m and 1e-9): S = 0.02^2 + 0.01^2 = 5e-4 (the odometry
  // floor of a step in place adds 9e-10), sqrt(S) = 0.02236 m. A reading 2.2 sigma long
  // (d^2 = 4.84) passes the 1-dof gate at 0.99 (6.63, 2.58 sigma) and fails it at 0.95 (3.84,
  // 1.96 sigma), whatever the features' individual_chi2_probability. A point landmark's
  // reading takes point_reading_chi2_probability's gate; the walls' reading_chi2_probability
  // (here 0.99, its default) does not widen it.
  SlamOptions o = readingOptions();
  o.readingChi2Probability = 0.99;
  o.initialSigmaXyM = 1e-7;
  o.initialSigmaThetaDeg = 1e-7;
  o.initialSigmaRangeScale = 1e-9;
  const double sigmaS = std::sqrt(0.02 * 0.02 + 0.01 * 0.01);
  const std::vector<results::Landmark> pole = {pointLandmark(2.0, 0.0, 0.02)};
  const std::vector<detect::RangeReading> off = {forwardReading(2.0 + 2.2 * sigmaS)};
  for (const double features : {0.5, 0.95, 0.99})
  {
    o.individualChi2Probability = features;
    o.pointReadingChi2Probability = 0.99;
    EXPECT_EQ(updatedBy(pole, off, o), std::vector<int>{0}) << features;
    o.pointReadingChi2Probability = 0.95;
    EXPECT_EQ(updatedBy(pole, off, o), std::vector<int>{}) << features;
  }
  // 1.9 sigma (d^2 = 3.61) passes both.
  o.pointReadingChi2Probability = 0.95;
  EXPECT_EQ(updatedBy(pole, {forwardReading(2.0 + 1.9 * sigmaS)}, o), std::vector<int>{0});
}

TEST(SlamEkfFilter, AReadingHitsOnlyTheNearestLandmarkInItsCone)
{
  // Two poles on the axis at 1 m and 2 m: the echo comes from the near one. A 1 m reading
  // updates it; a 2 m reading (the far one's range) updates neither: the far pole is hidden.
  const std::vector<results::Landmark> map = {pointLandmark(1.0, 0.0, 0.02), pointLandmark(2.0, 0.1, 0.02)};
  EXPECT_EQ(updatedBy(map, {forwardReading(1.0)}), std::vector<int>{0});
  EXPECT_EQ(updatedBy(map, {forwardReading(2.0)}), std::vector<int>{});
  // Alone, the far pole is hit by the same reading.
  EXPECT_EQ(updatedBy({map[1]}, {forwardReading(2.0)}), std::vector<int>{0});
  // Two poles 1 cm apart in range, both within the gate of a reading between them: ambiguous.
  EXPECT_EQ(updatedBy({pointLandmark(1.5, -0.2, 0.02), pointLandmark(1.51, 0.2, 0.02)}, {forwardReading(1.505)}),
            std::vector<int>{});
  // A mapped wall across the cone nearer than the pole hides it as well.
  results::Landmark wall;
  wall.type = results::LandmarkType::Line;
  wall.params = Eigen::Vector2d(0.8, 0.0);  // x = 0.8
  wall.covariance = Eigen::Matrix2d::Identity() * 1e-4;
  wall.extent = std::array<Point2, 2>{Point2(0.8, -1.0), Point2(0.8, 1.0)};
  EXPECT_EQ(updatedBy({map[0], wall}, {forwardReading(1.0)}), std::vector<int>{});
}

TEST(SlamEkfFilter, ReadingsFromDifferentPositionsAddTheirInformationToAPoint)
{
  // A robot known exactly (tiny prior, no odometry noise) sidesteps 0.5 m four times in front
  // of a pole with prior covariance P0; each position's reading is the exact range, so the
  // estimate never moves and the linearisation is the same as the analytic one. The EKF's
  // covariance must then be the information sum: (P0^-1 + sum u_k u_k^T / sigma^2)^-1, u_k the
  // unit vector from the k-th transducer position to the pole.
  SlamOptions options = readingOptions();
  options.initialSigmaXyM = 1e-7;
  options.initialSigmaThetaDeg = 1e-7;
  options.initialSigmaTurnScale = 1e-7;
  options.initialSigmaRangeScale = 1e-9;  // ranges of known scale: the information sum is exact
  OdometryNoiseModel still;
  still.sigmaXyPerM = still.sigmaXyPerRad = still.sigmaXyMin = still.sigmaThetaPerRad = still.sigmaThetaPerM = still.sigmaThetaMin = 0;
  EkfSlamFilter filter(options, still);
  filter.start(Pose2(0, 0, 0));
  const Eigen::Vector2d pole(3.0, 0.75);
  const double sigma = 0.01;
  Eigen::Matrix2d P0;
  P0 << 0.04, 0.01, 0.01, 0.02;
  results::Landmark l = pointLandmark(pole.x(), pole.y(), 0.1);
  l.covariance = P0;
  filter.addMap({l}, false);
  Eigen::Matrix2d information = P0.inverse();
  for (int k = 0; k < 4; ++k)
  {
    const Eigen::Vector2d at(0.0, 0.5 * k);
    detect::StepFeatures f;
    f.step = std::size_t(k);
    detect::RangeReading r = forwardReading((pole - at).norm(), sigma);
    r.aperture = degToRad(60.0);
    f.readings = {r};
    const StepReport report = filter.processStep(f, k == 0 ? Eigen::Vector3d::Zero() : Eigen::Vector3d(0, 0.5, 0));
    ASSERT_EQ(report.pointUpdates, 1u) << "position " << k;
    const Eigen::Vector2d u = (pole - at).normalized();
    information += u * u.transpose() / (sigma * sigma);
  }
  const Eigen::Matrix2d expected = information.inverse();
  const Eigen::Matrix2d P = filter.landmarks().at(0).covariance;
  EXPECT_LT((P - expected).cwiseAbs().maxCoeff(), 1e-6 * expected.cwiseAbs().maxCoeff())
      << "EKF\n" << P << "\nexpected\n" << expected;
  EXPECT_LT((filter.landmarks().at(0).params - pole).norm(), 1e-9);
  // The covariance shrank along the directions the readings measured: far below the prior.
  EXPECT_LT(P.trace(), 0.1 * P0.trace());
}

TEST(SlamEkfFilter, AReadingOfAnUpdatedWallsSonarDoesNotUpdateAPoint)
{
  // A pole 2 m ahead of sonar 0, whose 2 m reading would update it; in the second run a line
  // feature naming sonar 0 (as a motion line from one sonar does) updates the mapped wall
  // y = 2 in the same step: the reading is then the wall's and updates no point. (The wall's
  // normal is 90 degrees off sonar 0's axis, so it hides nothing in the cone.)
  results::Landmark wall;
  wall.type = results::LandmarkType::Line;
  wall.params = Eigen::Vector2d(2.0, kPi / 2);  // y = 2: beside the cone, hides nothing
  wall.covariance = Eigen::Matrix2d::Identity() * 1e-4;
  wall.extent = std::array<Point2, 2>{Point2(-1.0, 2.0), Point2(1.0, 2.0)};
  const results::Landmark pole = pointLandmark(2.0, 0.0, 0.02);
  for (const bool wallSeen : {false, true})
  {
    EkfSlamFilter filter(readingOptions(), OdometryNoiseModel{});
    filter.start(Pose2(0, 0, 0));
    filter.addMap({pole, wall}, false);
    detect::StepFeatures f;
    f.readings = {forwardReading(2.0)};
    if (wallSeen)
    {
      detect::LineFeature line;
      line.rho = 2.0;
      line.alpha = kPi / 2;
      line.covariance = Eigen::Matrix2d::Identity() * 1e-4;
      line.endpointA = Point2(-0.5, 2.0);
      line.endpointB = Point2(0.5, 2.0);
      line.clockwiseSensor = line.middleSensor = line.counterClockwiseSensor = 0;
      f.lines = {line};
    }
    const StepReport report = filter.processStep(f, Eigen::Vector3d::Zero());
    EXPECT_EQ(report.lineUpdates, wallSeen ? 1u : 0u);
    EXPECT_EQ(report.pointUpdates, wallSeen ? 0u : 1u) << "wall seen: " << wallSeen;
  }
}

TEST(SlamEkfFilter, ReadingsAloneUpdateThePointsOfTheSyntheticLoops)
{
  // The synthetic ring's readings follow the range model exactly (white noise of the sigma they
  // carry): with point_updates = readings every point update is a 1-component range reading,
  // and the run ends as close to the truth as the feature test above asks.
  SlamOptions options;
  options.pointUpdates = PointUpdates::Readings;
  options.pointReadingsMaxRadiusM = 0;  // every cylinder too: readings alone
  const LoopRun r = runLoops(options, 3, 7);
  std::size_t pointRows = 0;
  for (const auto& i : r.run->innovations())
    if (i.type == results::LandmarkType::Point)
    {
      ++pointRows;
      EXPECT_EQ(i.components, 1);
    }
  EXPECT_GT(pointRows, r.steps.size());  // more than one reading a step on average
  EXPECT_EQ(r.run->counts().pointUpdates, pointRows);
  EXPECT_LT(positionError(r.run->trajectory().back().pose, r.steps.back().truth), 0.10);
  // No MRPT update runs when every landmark takes readings, so nothing but the filter's own
  // mirroring after its rank-one updates clears the rounding-level asymmetry the prediction and
  // the initialisations leave: every landmark's covariance must be exactly symmetric.
  std::size_t asymmetric = 0;
  for (const results::Landmark& l : r.run->map()) asymmetric += l.covariance(0, 1) != l.covariance(1, 0);
  EXPECT_EQ(asymmetric, 0u);
}

// ---- Walls updated with raw range readings (line_updates = readings) ------------------------

namespace
{
results::Landmark wallLandmark(double rho, double alpha, const Point2& a, const Point2& b)
{
  results::Landmark wall;
  wall.type = results::LandmarkType::Line;
  wall.params = Eigen::Vector2d(rho, alpha);
  wall.covariance = Eigen::Matrix2d::Identity() * 1e-4;
  wall.extent = std::array<Point2, 2>{a, b};
  return wall;
}

SlamOptions wallReadingOptions()
{
  SlamOptions o;
  o.lineUpdates = LineUpdates::Readings;
  return o;
}

/// Walls updated by readings, gated by a local match's widened covariance once it recognises
/// them, the hold after a refused reading lifted by it; no openings, no merges.
SlamOptions localMatchWallReadingOptions()
{
  SlamOptions o = wallReadingOptions();
  o.wallOpeningDepthM = 0;
  o.localMatch = true;
  o.localMatchGatesWallReadings = true;
  o.localMatchLiftsRefusalHold = true;
  o.mergeDuplicates = false;
  return o;
}

/// Odometry without noise: every sigma 0.
OdometryNoiseModel exactOdometry()
{
  OdometryNoiseModel m;
  m.sigmaXyPerM = m.sigmaXyPerRad = m.sigmaXyMin = m.sigmaThetaPerRad = m.sigmaThetaPerM = m.sigmaThetaMin = 0;
  return m;
}

detect::LineFeature wallFeature(double rho, double alpha, detect::LineOrigin origin)
{
  detect::LineFeature line;
  line.rho = rho;
  line.alpha = alpha;
  line.covariance = Eigen::Matrix2d::Identity() * 1e-4;
  line.endpointA = Point2(rho * std::cos(alpha) - 0.3 * std::sin(alpha), rho * std::sin(alpha) + 0.3 * std::cos(alpha));
  line.endpointB = Point2(rho * std::cos(alpha) + 0.3 * std::sin(alpha), rho * std::sin(alpha) - 0.3 * std::cos(alpha));
  line.clockwiseSensor = line.middleSensor = line.counterClockwiseSensor = 0;
  line.origin = origin;
  line.readings = origin == detect::LineOrigin::Motion ? 6 : 3;
  return line;
}
}  // namespace

TEST(SlamEkfFilter, WallReadingsFromDifferentPositionsAddTheirInformationToAWall)
{
  // The wall x = 2, world (rho, alpha) = (2, 0), prior P0; a robot known exactly sidesteps
  // 0.5 m three times, its forward sonar reading the exact range 2 from each place. A reading
  // from (0, y) measures d = rho - y sin(alpha) - x cos(alpha), so H = (1, -y) by (rho, alpha):
  // the EKF's covariance must be the information sum (P0^-1 + sum H^T H / sigma^2)^-1 and the
  // estimate must not move. With line_updates = features the same readings update nothing.
  const double sigma = 0.01;
  Eigen::Matrix2d P0;
  P0 << 0.01, 0.002, 0.002, 0.004;
  results::Landmark wall = wallLandmark(2.0, 0.0, Point2(2.0, -1.0), Point2(2.0, 3.0));
  wall.covariance = P0;
  OdometryNoiseModel still;
  still.sigmaXyPerM = still.sigmaXyPerRad = still.sigmaXyMin = still.sigmaThetaPerRad = still.sigmaThetaPerM = still.sigmaThetaMin = 0;
  for (const LineUpdates mode : {LineUpdates::Readings, LineUpdates::Features})
  {
    SlamOptions options = wallReadingOptions();
    options.lineUpdates = mode;
    options.initialSigmaXyM = 1e-7;
    options.initialSigmaThetaDeg = 1e-7;
    options.initialSigmaTurnScale = 1e-7;
    options.initialSigmaRangeScale = 1e-9;  // ranges of known scale: the information sum is exact
    EkfSlamFilter filter(options, still);
    filter.start(Pose2(0, 0, 0));
    filter.addMap({wall}, false);
    Eigen::Matrix2d information = P0.inverse();
    std::size_t updates = 0;
    for (int k = 0; k < 4; ++k)
    {
      detect::StepFeatures f;
      f.step = std::size_t(k);
      detect::RangeReading r = forwardReading(2.0, sigma);
      r.wallLobe = degToRad(20.0);
      f.readings = {r};
      const StepReport report = filter.processStep(f, k == 0 ? Eigen::Vector3d::Zero() : Eigen::Vector3d(0, 0.5, 0));
      updates += report.lineUpdates;
      for (const auto& i : report.innovations) EXPECT_EQ(i.type, results::LandmarkType::Line);
      const Eigen::RowVector2d H(1.0, -0.5 * k);
      information += H.transpose() * H / (sigma * sigma);
    }
    const Eigen::Matrix2d P = filter.landmarks().at(0).covariance;
    EXPECT_LT((filter.landmarks().at(0).params - Eigen::Vector2d(2.0, 0.0)).norm(), 1e-9);
    if (mode == LineUpdates::Features)
    {
      EXPECT_EQ(updates, 0u);
      EXPECT_LT((P - P0).cwiseAbs().maxCoeff(), 1e-12);
      continue;
    }
    EXPECT_EQ(updates, 4u);
    const Eigen::Matrix2d expected = information.inverse();
    EXPECT_LT((P - expected).cwiseAbs().maxCoeff(), 1e-6 * expected.cwiseAbs().maxCoeff())
        << "EKF\n" << P << "\nexpected\n" << expected;
    EXPECT_LT(P.trace(), 0.1 * P0.trace());
  }
}

TEST(SlamEkfFilter, AWallReadingNeedsTheLobeTheExtentAndTheNearestEcho)
{
  // The wall x = 2 ahead of a forward sonar whose wall lobe is 20 degrees.
  const auto updates = [](const std::vector<results::Landmark>& map, const detect::RangeReading& r) {
    EkfSlamFilter filter(wallReadingOptions(), OdometryNoiseModel{});
    filter.start(Pose2(0, 0, 0));
    filter.addMap(map, false);
    detect::StepFeatures f;
    f.readings = {r};
    return filter.processStep(f, Eigen::Vector3d::Zero()).lineUpdates;
  };
  detect::RangeReading ahead = forwardReading(2.0);
  ahead.wallLobe = degToRad(20.0);
  const results::Landmark wall = wallLandmark(2.0, 0.0, Point2(2.0, -1.0), Point2(2.0, 1.0));
  EXPECT_EQ(updates({wall}, ahead), 1u);
  // Turned 19 and 21 degrees (the wall's normal 19 / 21 degrees off the axis): in and out
  // of the lobe; the reading is the perpendicular range either way.
  for (const auto& [deg, expected] : {std::pair{19.0, 1u}, std::pair{21.0, 0u}})
  {
    detect::RangeReading turned = ahead;
    turned.transducer = Pose2(0, 0, degToRad(deg));
    EXPECT_EQ(updates({wall}, turned), expected) << deg << " degrees";
  }
  // The foot of the normal, (2, 0), 1.5 m beyond a seen extent ending at y = 1.5 (more than
  // line_extent_gap_m, 1 m): a wall not seen there yet.
  EXPECT_EQ(updates({wallLandmark(2.0, 0.0, Point2(2.0, 1.5), Point2(2.0, 3.0))}, ahead), 0u);
  // A range 0.2 m off (20 sigma) fails the gate; a pole 1 m ahead in the cone hides the wall.
  EXPECT_EQ(updates({wall}, forwardReading(2.2)), 0u);
  EXPECT_EQ(updates({wall, pointLandmark(1.0, 0.0, 0.02)}, ahead), 0u);
  // Two parallel walls 1 cm apart, both within the gate: ambiguous.
  EXPECT_EQ(updates({wall, wallLandmark(2.01, 0.0, Point2(2.01, -1.0), Point2(2.01, 1.0))}, ahead), 0u);
}

TEST(SlamEkfFilter, AWallReadingAfterARefusedOneOfTheSameStretchDoesNotUpdate)
{
  // A sonar reading is the first echo inside its beam, so it is the wall's perpendicular range
  // only where the wall is flat across the beam's footprint. A door frame is not: its jambs
  // stand 4 cm proud of the corridor wall (pioneer_office), and between them the recess gives
  // readings 12 cm long that fail the gate, while the jambs' readings, 2-4 cm short, pass it
  // (about 1 cm sigma) and each turned the heading by up to 0.5 degrees. So the transducer's
  // next reading after a refused one is not trusted where its beam covers the same stretch.
  // The wall x = 2 ahead, the beam 30 degrees wide: its footprint on the wall is
  // y = +-2 tan(15 deg) = +-0.54 m. The openings a long refusal marks (wall_opening_depth_m, off
  // by default) are the next test's: off here too, so that the last reading below is the
  // refused-beam rule's alone.
  SlamOptions options = wallReadingOptions();
  options.wallOpeningDepthM = 0;
  EkfSlamFilter filter(options, OdometryNoiseModel{});
  filter.start(Pose2(0, 0, 0));
  filter.addMap({wallLandmark(2.0, 0.0, Point2(2.0, -1.0), Point2(2.0, 1.0))}, false);
  const auto step = [&](std::size_t k, const detect::RangeReading& r) {
    detect::StepFeatures f;
    f.step = k;
    f.readings = {r};
    return filter.processStep(f, Eigen::Vector3d::Zero()).lineUpdates;
  };
  // 0.12 m long (a recess): fails the gate; its beam covered y in [-0.54, 0.54].
  EXPECT_EQ(step(1, forwardReading(2.12)), 0u);
  // 2 cm short (a jamb) from the same place: within the gate (it updates a fresh filter), but
  // it is the same transducer's next reading and its beam covers the same stretch.
  {
    EkfSlamFilter fresh(wallReadingOptions(), OdometryNoiseModel{});
    fresh.start(Pose2(0, 0, 0));
    fresh.addMap({wallLandmark(2.0, 0.0, Point2(2.0, -1.0), Point2(2.0, 1.0))}, false);
    detect::StepFeatures f;
    f.readings = {forwardReading(1.98)};
    EXPECT_EQ(fresh.processStep(f, Eigen::Vector3d::Zero()).lineUpdates, 1u);
  }
  EXPECT_EQ(step(2, forwardReading(1.98)), 0u);
  // Its next reading, exact, updates (the refusal is forgotten after one reading).
  EXPECT_EQ(step(3, forwardReading(2.0)), 1u);
  // Another refusal, then the next reading from 1.6 m along the wall (beam y in [1.06, 2.14],
  // clear of the refused one's; the foot 0.6 m beyond the seen extent, whose end (2, 1) lies
  // 16.7 degrees off the axis, out of the beam: reading_beyond_extent lets it pair): updates.
  EXPECT_EQ(step(4, forwardReading(2.12)), 0u);
  detect::RangeReading along = forwardReading(2.0);
  along.transducer = Pose2(0, 1.6, 0);
  EXPECT_EQ(step(5, along), 1u);
}

TEST(SlamEkfFilter, AWallReadingBeyondItsExtentNearASeenOpeningDoesNotUpdate)
{
  // A framed door (pioneer_office): the wall x = 2 ahead of a forward sonar, seen for y in
  // [-1, 0]; a door recess 0.12 m deep beyond it, then a jamb 2 cm proud of the face. The beam
  // is 10 degrees wide, its footprint on the wall y +- 2 tan(5 deg) = y +- 0.175 m; the robot is
  // known exactly and steps along +y.
  const auto run = [](double openingDepth) {
    SlamOptions options = wallReadingOptions();
    options.wallOpeningDepthM = openingDepth;
    options.wallOpeningMarginM = 0.15;
    OdometryNoiseModel still;
    still.sigmaXyPerM = still.sigmaXyPerRad = still.sigmaXyMin = still.sigmaThetaPerRad = still.sigmaThetaPerM = still.sigmaThetaMin = 0;
    EkfSlamFilter filter(options, still);
    filter.start(Pose2(0, 0, 0));
    filter.addMap({wallLandmark(2.0, 0.0, Point2(2.0, -1.0), Point2(2.0, 0.0))}, false);
    std::vector<std::size_t> updates;
    double y = 0;
    for (const auto& [at, range] : std::vector<std::pair<double, double>>{
             {0.0, 2.0}, {0.4, 2.12}, {0.5, 1.98}, {0.6, 1.98}, {0.95, 2.0}})
    {
      detect::RangeReading r = forwardReading(range);
      r.aperture = degToRad(10.0);
      r.wallLobe = degToRad(20.0);
      detect::StepFeatures f;
      f.step = updates.size();
      f.readings.push_back(r);
      updates.push_back(filter.processStep(f, Eigen::Vector3d(0, at - y, 0)).lineUpdates);
      y = at;
    }
    return updates;
  };
  // y = 0: the face, inside the seen extent: updates. y = 0.4: 0.12 m long (the recess),
  // refused by the gate and long by more than wall_opening_depth_m (0.06) with the wall's
  // normal inside the cone: its footprint [0.225, 0.575] is an opening. y = 0.5: 2 cm short
  // (the jamb), refused as the transducer's next reading after a refused one over the same
  // stretch. y = 0.6: 2 cm short again, within the gate (without the rule it updates), but its
  // foot lies beyond the seen extent (which ends at y = 0) and its footprint [0.425, 0.775]
  // overlaps the opening: not the face, refused. y = 0.95: the face beyond the door, its
  // footprint [0.775, 1.125] 0.2 m clear of the opening (more than the 0.15 m margin): updates.
  EXPECT_EQ(run(0.06), (std::vector<std::size_t>{1, 0, 0, 0, 1}));
  // Without the rule (wall_opening_depth_m = 0) the jamb's second reading updates the wall.
  EXPECT_EQ(run(0.0), (std::vector<std::size_t>{1, 0, 0, 1, 1}));
}

TEST(SlamEkfFilter, ASightingTooUncertainToPlaceUpdatesNothing)
{
  // A mapped wall x = 2 (sigma 1 cm) and a point landmark at (1, 0.5) (sigma 1 cm); the robot at
  // the origin facing the wall, with a start sigma of 5 cm or of 0.5 m in x and y. One step:
  // a forward reading of the wall (2.0 m, sigma 1 cm), and a point feature of the landmark
  // (sigma 1 cm). The reading's predicted sigma is about sqrt(sigma_x^2 + 1e-4 + 1e-4): 0.052
  // or 0.5 m; the point's about sigma_xy as well. max_pairing_sigma_m = 0.2 (0 = off) leaves
  // the 5 cm robot's sightings alone and refuses the 0.5 m robot's: both would be gated in, as
  // both fit exactly.
  const auto updates = [](double startSigma, double maxPairingSigma) {
    SlamOptions options = wallReadingOptions();
    options.pointUpdates = PointUpdates::Features;  // the point's feature is what is refused
    options.initialSigmaXyM = startSigma;
    options.maxPairingSigmaM = maxPairingSigma;
    options.localMatch = false;
    EkfSlamFilter filter(options, OdometryNoiseModel{});
    filter.start(Pose2(0, 0, 0));
    filter.addMap({wallLandmark(2.0, 0.0, Point2(2.0, -1.0), Point2(2.0, 1.0)), pointLandmark(1.0, 0.5, 0.01)},
                  false);
    detect::StepFeatures f;
    f.readings.push_back(forwardReading(2.0));
    f.points.push_back(pointSeen(Eigen::Vector2d(1.0, 0.5), Pose2(0, 0, 0), 0.01));
    const StepReport report = filter.processStep(f, Eigen::Vector3d::Zero());
    return std::make_pair(report.lineUpdates, report.pointUpdates);
  };
  using Counts = std::pair<std::size_t, std::size_t>;
  EXPECT_EQ(updates(0.05, 0.0), Counts(1, 1));
  EXPECT_EQ(updates(0.05, 0.2), Counts(1, 1));
  EXPECT_EQ(updates(0.5, 0.0), Counts(1, 1));
  EXPECT_EQ(updates(0.5, 0.2), Counts(0, 0));
}

TEST(SlamEkfFilter, WallsNearlySquareAreConstrainedOnceToMeetAtRightAngles)
{
  // The reference wall y = 0 (alpha 90 degrees, the map's first wall 4 m long, alpha sigma
  // 0.1 degree) and three more, each 3 m long unless said, alpha sigma 2 degrees, no
  // cross-covariance: x = 3 at alpha 1 degree (1 degree off square), x = 5 at alpha 10 degrees
  // (beyond right_angle_tolerance_deg 3: left alone), and x = 7 at alpha 1 degree but 1 m long
  // (below right_angle_min_length_m 2: left alone). right_angle_sigma_deg 0.2: the scalar
  // update of off = alpha_j - alpha_ref - k 90 leaves off * sigma^2 / S with
  // S = 2^2 + 0.1^2 + 0.2^2 = 4.05 deg^2, 0.04 / 4.05 degrees, and moves the reference by
  // off * 0.1^2 / S. A second step changes nothing: each wall is constrained once.
  SlamOptions options;
  options.rightAngleSigmaDeg = 0.2;
  options.rightAngleToleranceDeg = 3.0;
  options.rightAngleMinLengthM = 2.0;
  EkfSlamFilter filter(options, OdometryNoiseModel{});
  filter.start(Pose2(0, 0, 0));
  const auto wall = [](double rho, double alphaDeg, double sigmaDeg, double y0, double y1, bool horizontal) {
    const double alpha = degToRad(alphaDeg);
    const Point2 a = horizontal ? Point2(y0, 0.0) : Point2(rho, y0), b = horizontal ? Point2(y1, 0.0) : Point2(rho, y1);
    results::Landmark l = wallLandmark(rho, alpha, a, b);
    l.covariance = Eigen::Vector2d(1e-4, std::pow(degToRad(sigmaDeg), 2)).asDiagonal();
    return l;
  };
  filter.addMap({wall(0.0, 90.0, 0.1, 0.0, 4.0, true), wall(3.0, 1.0, 2.0, 0.0, 3.0, false),
                 wall(5.0, 10.0, 2.0, 0.0, 3.0, false), wall(7.0, 1.0, 2.0, 0.0, 1.0, false)},
                false);
  const auto alphaDeg = [&](std::size_t j) { return radToDeg(filter.landmarks().at(j).params.y()); };
  const StepReport first = filter.processStep(detect::StepFeatures{}, Eigen::Vector3d::Zero());
  EXPECT_EQ(first.rightAngles, 1u);
  const double S = 4.0 + 0.01 + 0.04;
  EXPECT_NEAR(alphaDeg(1) - (alphaDeg(0) - 90.0), 1.0 * 0.04 / S, 1e-6);
  EXPECT_NEAR(alphaDeg(0), 90.0 + 1.0 * 0.01 / S, 1e-6);
  EXPECT_NEAR(alphaDeg(2), 10.0, 1e-9);
  EXPECT_NEAR(alphaDeg(3), 1.0, 1e-9);
  const double after = alphaDeg(1);
  const StepReport second = filter.processStep(detect::StepFeatures{}, Eigen::Vector3d::Zero());
  EXPECT_EQ(second.rightAngles, 0u);
  EXPECT_NEAR(alphaDeg(1), after, 1e-12);
}

TEST(SlamEkfFilter, AWallReadingAfterARefusedOneIsTakenWhenALocalMatchRecognisesTheWall)
{
  // The wall x = 2 ahead, mapped (rho, alpha) = (2, 0) with 1 cm sigma and seen for y in [-1, -0.6]
  // (the reading's foot (2, 0) lies 0.6 m beyond: read there for the first time; the extent's end
  // lies 16.7 degrees off the beam's axis, out of the beam, so reading_beyond_extent lets the
  // reading pair); the robot known
  // exactly at the origin (no odometry noise) but in truth 6 cm nearer: its forward sonar reads
  // 1.94. The reading's innovation -0.06 against sqrt(1e-4 + 1e-4) = 1.41 cm gives d^2 = 18 > 6.63
  // (the 99 % 1-dof gate): refused. Next step the same reading comes with a line feature of the wall
  // at rho 1.94 (1 cm sigma): against the step's gate d^2 = 18 > 9.21 (2 dof), unpaired; the local
  // match (a return: local_match_revisit_travel_m = 0) widens the robot's covariance by 0.3 m and 5
  // degrees, pairs it with the wall (its only landmark) and, with local_match_gates_wall_readings,
  // gates the wall's readings the same way: 0.06^2 / (2e-4 + 0.3^2) = 0.04. The reading is the
  // transducer's next after a refused one over the same footprint, so without
  // local_match_lifts_refusal_hold it is held; with it the recognition takes it, but only beyond the
  // seen extent. max_pairing_sigma_m 0.2 leaves the recognised reading alone although its widened
  // sigma is sqrt(2e-4 + 0.09) = 0.3003 m: the match recognised the wall (the rule's exception).
  const auto run = [](bool lift, bool withFeature, double seenTo = -0.6, double maxPairingSigma = 0.0) {
    SlamOptions options = localMatchWallReadingOptions();
    options.localMatchRevisitTravelM = 0;
    options.localMatchLiftsRefusalHold = lift;
    options.maxPairingSigmaM = maxPairingSigma;
    EkfSlamFilter filter(options, exactOdometry());
    filter.start(Pose2(0, 0, 0));
    filter.addMap({wallLandmark(2.0, 0.0, Point2(2.0, -1.0), Point2(2.0, seenTo))}, false);
    std::vector<std::size_t> updates;
    for (std::size_t k = 0; k < 2; ++k)
    {
      detect::StepFeatures f;
      f.step = k;
      f.readings = {forwardReading(1.94)};
      if (k == 1 && withFeature) f.lines = {wallFeature(1.94, 0.0, detect::LineOrigin::Motion)};
      updates.push_back(filter.processStep(f, Eigen::Vector3d::Zero()).lineUpdates);
    }
    return std::pair{updates, filter.localMatches()};
  };
  const auto [held, heldMatches] = run(false, true);
  EXPECT_EQ(held, (std::vector<std::size_t>{0, 0}));
  EXPECT_EQ(heldMatches, 1u);
  const auto [taken, takenMatches] = run(true, true);
  EXPECT_EQ(taken, (std::vector<std::size_t>{0, 1}));
  EXPECT_EQ(takenMatches, 1u);
  EXPECT_EQ(run(true, true, -0.6, 0.2).first, (std::vector<std::size_t>{0, 1}));
  // Without a match the reading fails the unwidened gate, the rule or not.
  EXPECT_EQ(run(true, false).first, (std::vector<std::size_t>{0, 0}));
  // The wall seen for y in [-1, 1], the foot inside: the hold stays, match or not.
  const auto [inside, insideMatches] = run(true, true, 1.0);
  EXPECT_EQ(inside, (std::vector<std::size_t>{0, 0}));
  EXPECT_EQ(insideMatches, 1u);
}

TEST(SlamEkfFilter, AWallWhoseReadingsADriftedPoseRefusesTriggersTheLocalMatch)
{
  // The wall y = 1, mapped (rho, alpha) = (1, 90 degrees), rho sigma 1 cm, alpha sigma 0.0057
  // degrees (1e-4 rad), seen for x in [-1, 10]. The robot starts at the origin heading along +x,
  // known exactly (no odometry noise), and steps 0.25 m along +x per step. Its left sonar (at the
  // robot's centre, axis +90 degrees, 10 degrees wide: its footprint on the wall x +- 0.09 m, so
  // consecutive readings do not overlap) reads 0.94: the robot is in truth 6 cm nearer the wall.
  // The innovation -0.06 against S = 1e-4 (reading) + 1e-4 (rho) + 0.005^2 (range scale)
  // = 2.25e-4 gives d^2 = 16 > 3.84 (the 95 % 1-dof gate): every reading is refused. With the
  // match's widening (0.3 m on x and y, dh/dy = -1) S = 0.09023 and d^2 = 0.04: the refusals
  // fit a drifted pose. local_match_lost_wall_travel_m = 1: the refusals at travel 0, 0.25, ...
  // span 1 m after step 4 (travel 1.0), so at step 5 (travel 1.25, the last refusal 0.25 m ago,
  // within half of 1 m) the wall has lost the robot. A motion line of the wall (rho 0.94 in the
  // robot frame, 1 cm sigma) comes at steps 4 and 5: against the step's 2-dof gate d^2 = 16 >
  // 5.99, unpaired. No return (local_match_revisit_travel_m 10 m) and no large sigma trigger
  // the match, so without the rule nothing does. At step 4 the refusals span 0.75 m: no match;
  // at step 5 the match pairs the line, and the wall's reading, gated with the widening, updates.
  struct Run
  {
    std::vector<std::size_t> updates;
    std::size_t matches = 0;
  };
  const auto run = [](double lostTravel, double range, std::size_t readingSteps, std::vector<std::size_t> lineSteps) {
    SlamOptions options = localMatchWallReadingOptions();
    options.localMatchLostWallTravelM = lostTravel;
    EkfSlamFilter filter(options, exactOdometry());
    filter.start(Pose2(0, 0, 0));
    results::Landmark wall = wallLandmark(1.0, kPi / 2, Point2(-1.0, 1.0), Point2(10.0, 1.0));
    wall.covariance = Eigen::Vector2d(1e-4, 1e-8).asDiagonal();
    filter.addMap({wall}, false);
    Run out;
    const std::size_t steps = std::max(readingSteps, lineSteps.back() + 1);
    for (std::size_t k = 0; k < steps; ++k)
    {
      detect::StepFeatures f;
      f.step = k;
      if (k < readingSteps)
      {
        detect::RangeReading r = forwardReading(range);
        r.transducer = Pose2(0, 0, kPi / 2);
        r.aperture = degToRad(10.0);
        f.readings = {r};
      }
      if (std::find(lineSteps.begin(), lineSteps.end(), k) != lineSteps.end())
        f.lines = {wallFeature(0.94, kPi / 2, detect::LineOrigin::Motion)};
      out.updates.push_back(filter.processStep(f, Eigen::Vector3d(k == 0 ? 0.0 : 0.25, 0, 0)).lineUpdates);
    }
    out.matches = filter.localMatches();
    return out;
  };
  const Run lost = run(1.0, 0.94, 6, {4, 5});
  EXPECT_EQ(lost.updates, (std::vector<std::size_t>{0, 0, 0, 0, 0, 1}));
  EXPECT_EQ(lost.matches, 1u);
  // Without the rule the refusals go on and no match is tried.
  const Run off = run(0.0, 0.94, 6, {4, 5});
  EXPECT_EQ(off.updates, (std::vector<std::size_t>(6, 0)));
  EXPECT_EQ(off.matches, 0u);
  // Readings 0.85 m short (another surface, a wall read through one not yet mapped): d^2 =
  // 0.7225 / 0.09023 = 8.0 fails even the widened gate, so they do not say the pose drifted.
  EXPECT_EQ(run(1.0, 0.15, 6, {4, 5}).matches, 0u);
  // A wall left behind: refused at travel 0-1.0 (steps 0-4), then no more readings; at step 7
  // (travel 1.75) the last refusal lies 0.75 m back, more than half of 1 m: not lost.
  EXPECT_EQ(run(1.0, 0.94, 5, {7}).matches, 0u);
  // The same with the line at step 6 (0.5 m back): still lost, the match is tried and accepted.
  EXPECT_EQ(run(1.0, 0.94, 5, {6}).matches, 1u);
}

TEST(SlamEkfFilter, TwoWallsThatLostTheRobotTogetherGrowItsCovarianceAndTakeTheirReadingsAgain)
{
  // A corridor: the walls y = 1 and y = -1, mapped (rho, alpha) = (1, +-90 degrees), rho sigma
  // 1 cm, alpha sigma 1e-4 rad, seen for x in [-1, 10]. The robot starts at the origin heading
  // along +x, known exactly (no odometry noise), and steps 0.25 m along +x per step; in truth it
  // is 6 cm nearer the left wall, so its left sonar (axis +90 degrees) reads 0.94 and its right
  // one (-90 degrees) 1.06. Each reading's innovation, +-0.06 against S = 1e-4 (reading) + 1e-4
  // (rho) + 0.005^2 (range scale) = 2.25e-4, gives d^2 = 16 > 3.84: refused, and each fits the
  // match's widened gate (d^2 = 0.04), so at step 5 (travel 1.25 m, the refusals spanning 1 m)
  // both walls have lost the robot (as in AWallWhoseReadingsADriftedPoseRefusesTriggersTheLocalMatch).
  // No feature comes, so no local match can recognise them. With lost_walls_sigma_xy_m = 0.075
  // (local_match_min_pairings 2: two walls) the robot's x and y variances grow by 0.075^2 before
  // the step's readings: the left one's S = 0.005625 + 2.25e-4, d^2 = 0.62, and both update.
  // They measure y with opposite signs (dh/dy = -1 and +1), so the shared range scale cancels
  // in their difference and y = 0.06 p / (p + (2e-4 + 2e-4) / 4) = 0.0590 for p = 0.075^2;
  // the walls, no longer lost, take the readings of the steps after through their own gate.
  struct Run
  {
    std::vector<std::size_t> updates;
    double y = 0;
    std::size_t growths = 0;
  };
  const auto run = [](double sigmaXy, bool bothSonars, int minPairings) {
    SlamOptions options = localMatchWallReadingOptions();
    options.localMatchLostWallTravelM = 1.0;
    options.localMatchMinPairings = minPairings;
    options.lostWallsSigmaXyM = sigmaXy;
    options.lostWallsSigmaThetaDeg = sigmaXy > 0 ? 1.25 : 0.0;
    EkfSlamFilter filter(options, exactOdometry());
    filter.start(Pose2(0, 0, 0));
    results::Landmark left = wallLandmark(1.0, kPi / 2, Point2(-1.0, 1.0), Point2(10.0, 1.0));
    results::Landmark right = wallLandmark(1.0, -kPi / 2, Point2(-1.0, -1.0), Point2(10.0, -1.0));
    left.covariance = right.covariance = Eigen::Vector2d(1e-4, 1e-8).asDiagonal();
    filter.addMap({left, right}, false);
    Run out;
    for (std::size_t k = 0; k < 8; ++k)
    {
      detect::StepFeatures f;
      f.step = k;
      for (const double side : {1.0, -1.0})
      {
        if (side < 0 && !bothSonars) continue;
        detect::RangeReading r = forwardReading(side > 0 ? 0.94 : 1.06);
        r.sensor = side > 0 ? 0 : 1;
        r.transducer = Pose2(0, 0, side * kPi / 2);
        r.aperture = degToRad(10.0);
        f.readings.push_back(r);
      }
      out.updates.push_back(filter.processStep(f, Eigen::Vector3d(k == 0 ? 0.0 : 0.25, 0, 0)).lineUpdates);
      if (k == 5) out.y = filter.robotPose().y;
    }
    out.growths = filter.lostWallGrowths();
    return out;
  };
  const Run grown = run(0.075, true, 2);
  EXPECT_EQ(grown.updates, (std::vector<std::size_t>{0, 0, 0, 0, 0, 2, 2, 2}));
  EXPECT_NEAR(grown.y, 0.0590, 0.0015);
  EXPECT_EQ(grown.growths, 1u);
  // Off: the refusals go on for the whole stretch.
  const Run off = run(0.0, true, 2);
  EXPECT_EQ(off.updates, (std::vector<std::size_t>(8, 0)));
  EXPECT_EQ(off.growths, 0u);
  // One wall lost is fewer than local_match_min_pairings 2: nothing grows.
  EXPECT_EQ(run(0.075, false, 2).growths, 0u);
  // With local_match_min_pairings 1 one lost wall is enough.
  EXPECT_EQ(run(0.075, false, 1).growths, 1u);
}

TEST(SlamEkfFilter, TheRightAnglePriorsGateIsRightAngleChi2Probability)
{
  // The reference wall y = 0 (alpha 90 degrees, 4 m long, sigma 0.1 degree) and the wall x = 3
  // at alpha 2 degrees (3 m long, sigma 0.7 degrees), within right_angle_tolerance_deg 3 of
  // square: S = 0.7^2 + 0.1^2 + 0.2^2 = 0.54 deg^2, d^2 = 4 / 0.54 = 7.41, above the 99 % 1-dof
  // gate 6.63 and below the 99.9 % one 10.83. Refused at 0.99 (the wall keeps its 2 degrees);
  // at 0.999, and with no gate (1), the scalar update leaves off * sigma^2 / S:
  // alpha_j - (alpha_ref - 90) = 2 * 0.04 / 0.54 = 0.148 degrees.
  const auto offSquare = [](double probability) {
    SlamOptions options;
    options.rightAngleSigmaDeg = 0.2;
    options.rightAngleToleranceDeg = 3.0;
    options.rightAngleMinLengthM = 2.0;
    options.rightAngleChi2Probability = probability;
    EkfSlamFilter filter(options, OdometryNoiseModel{});
    filter.start(Pose2(0, 0, 0));
    results::Landmark reference = wallLandmark(0.0, kPi / 2, Point2(0.0, 0.0), Point2(4.0, 0.0));
    reference.covariance = Eigen::Vector2d(1e-4, std::pow(degToRad(0.1), 2)).asDiagonal();
    results::Landmark wall = wallLandmark(3.0, degToRad(2.0), Point2(3.0, 0.0), Point2(3.0, 3.0));
    wall.covariance = Eigen::Vector2d(1e-4, std::pow(degToRad(0.7), 2)).asDiagonal();
    filter.addMap({reference, wall}, false);
    const StepReport report = filter.processStep(detect::StepFeatures{}, Eigen::Vector3d::Zero());
    const auto alphaDeg = [&](std::size_t j) { return radToDeg(filter.landmarks().at(j).params.y()); };
    return std::pair{report.rightAngles, alphaDeg(1) - (alphaDeg(0) - 90.0)};
  };
  const auto [refused, refusedOff] = offSquare(0.99);
  EXPECT_EQ(refused, 0u);
  EXPECT_NEAR(refusedOff, 2.0, 1e-9);
  for (const double probability : {0.999, 1.0})
  {
    const auto [taken, takenOff] = offSquare(probability);
    EXPECT_EQ(taken, 1u);
    EXPECT_NEAR(takenOff, 2.0 * 0.04 / 0.54, 1e-6);
  }
}

TEST(SlamEkfFilter, WithWallReadingsALineFeatureIsRecordedWithoutUpdating)
{
  // A mapped wall y = 2 and a line feature of it, exact. With line_updates = readings the
  // wall's readings update it, so neither a motion line nor a triplet line (fits to readings)
  // updates anything (the covariance stays), but each is still the smoother's association;
  // with features both update.
  const results::Landmark wall = wallLandmark(2.0, kPi / 2, Point2(-1.0, 2.0), Point2(1.0, 2.0));
  for (const auto origin : {detect::LineOrigin::Motion, detect::LineOrigin::Triplet})
    for (const LineUpdates mode : {LineUpdates::Readings, LineUpdates::Features})
    {
      SlamOptions options;
      options.lineUpdates = mode;
      EkfSlamFilter filter(options, OdometryNoiseModel{});
      filter.start(Pose2(0, 0, 0));
      filter.addMap({wall}, false);
      detect::StepFeatures f;
      f.lines = {wallFeature(2.0, kPi / 2, origin)};
      const StepReport report = filter.processStep(f, Eigen::Vector3d::Zero());
      const bool updated = mode == LineUpdates::Features;
      EXPECT_EQ(report.lineUpdates, updated ? 1u : 0u);
      ASSERT_EQ(report.associations.size(), 1u);
      EXPECT_EQ(report.associations[0].landmarkId, 0);
      const double change = (filter.landmarks().at(0).covariance - wall.covariance).cwiseAbs().maxCoeff();
      if (updated)
        EXPECT_GT(change, 1e-6);
      else
        EXPECT_LT(change, 1e-12);
    }
}

TEST(SlamEkfFilter, WallReadingsAtDifferentRangesEstimateTheRangeScale)
{
  // The robot and the wall x = 2 known exactly; the robot backs away 0.5 m at a time and every
  // reading is the geometric range d_k times 1.004 (air 2.4 degrees C warmer than the
  // electronics assume, with the sign the electronics give it). A reading is h = (1 + k) d_k,
  // linear in the scale error k, so the EKF's sequential updates are the linear least squares
  // exactly: k = sum(d (z - d)) / (sigma^2 / sigma0^2 + sum d^2), its variance
  // (1 / sigma0^2 + sum d^2 / sigma^2)^-1.
  const double sigma = 0.01, sigma0 = 0.005, trueScale = 0.004;
  SlamOptions options = wallReadingOptions();
  options.initialSigmaXyM = 1e-9;
  options.initialSigmaThetaDeg = 1e-9;
  options.initialSigmaTurnScale = 1e-9;
  options.initialSigmaRangeScale = sigma0;
  OdometryNoiseModel still;
  still.sigmaXyPerM = still.sigmaXyPerRad = still.sigmaXyMin = still.sigmaThetaPerRad = still.sigmaThetaPerM = still.sigmaThetaMin = 0;
  EkfSlamFilter filter(options, still);
  filter.start(Pose2(0, 0, 0));
  results::Landmark wall = wallLandmark(2.0, 0.0, Point2(2.0, -1.0), Point2(2.0, 1.0));
  wall.covariance = Eigen::Matrix2d::Identity() * 1e-18;
  filter.addMap({wall}, false);
  double numerator = 0, information = sigma * sigma / (sigma0 * sigma0);
  for (int k = 0; k < 4; ++k)
  {
    const double d = 2.0 + 0.5 * k;
    detect::StepFeatures f;
    f.step = std::size_t(k);
    detect::RangeReading r = forwardReading(d * (1 + trueScale), sigma);
    r.wallLobe = degToRad(20.0);
    f.readings = {r};
    const StepReport report = filter.processStep(f, k == 0 ? Eigen::Vector3d::Zero() : Eigen::Vector3d(-0.5, 0, 0));
    ASSERT_EQ(report.lineUpdates, 1u) << "position " << k;
    numerator += d * (r.range - d);
    information += d * d;
  }
  EXPECT_NEAR(filter.rangeScaleError(), numerator / information, 1e-9);
  EXPECT_NEAR(filter.rangeScaleErrorSigma(), sigma / std::sqrt(information), 1e-9);
  // Four readings of 1 cm noise at 2-3.5 m against a 0.5 % prior: most of the way to the truth.
  EXPECT_NEAR(filter.rangeScaleError(), trueScale, 0.001);
}

namespace
{
/// Four steps in front of a wall 2 m ahead, the robot turning in place 3 degrees a step after
/// the first: three sonars of a 0.2 m ring (at -22.5, 0 and 22.5 degrees, each 0.2 m out along
/// its axis) read it every step, with the same twelve noise draws of sigma `sigma` in every
/// run. Steps are numbered from `firstStep`; returns each step's wall-reading updates.
std::vector<std::size_t> readWallWhileTurningInPlace(EkfSlamFilter& filter, std::size_t firstStep, double sigma)
{
  const double noise[] = {0.011, -0.007, 0.004, -0.012, 0.009, 0.002, -0.005, 0.013, -0.010, 0.006, -0.003, 0.008};
  int drawn = 0;
  double heading = 0;
  std::vector<std::size_t> updates;
  for (int k = 0; k < 4; ++k)
  {
    const double turn = k == 0 ? 0.0 : degToRad(-3.0);
    heading += turn;
    detect::StepFeatures f;
    f.step = firstStep + std::size_t(k);
    for (int s = 0; s < 3; ++s)
    {
      const double phi = degToRad(22.5 * (s - 1));
      // The transducer is 0.2 m out along its axis: its distance to the wall 2 m ahead.
      detect::RangeReading r = forwardReading(2.0 - 0.2 * std::cos(heading + phi) + noise[drawn++], sigma);
      r.sensor = std::size_t(s);
      r.transducer = Pose2(0.2 * std::cos(phi), 0.2 * std::sin(phi), phi);
      r.wallLobe = degToRad(40.0);
      f.readings.push_back(r);
    }
    updates.push_back(filter.processStep(f, Eigen::Vector3d(0, 0, turn)).lineUpdates);
  }
  return updates;
}
}  // namespace

TEST(SlamEkfFilter, WallReadingsGiveTheSameWallWhereverTheWorldsOriginIs)
{
  // One room, written in two world frames: origin at the robot (the wall x = 2, rho = 2) and
  // origin 20 m away on each axis (the same wall x = 22, rho = 22). The robot, known exactly,
  // turns in place; three sonars of a 0.2 m ring read the wall with the same noisy ranges in
  // both. The wall's prior is one Gaussian: well known at the robot's foot (1 cm), its
  // direction to 4.6 degrees (a triplet line's), carried to the second frame by
  // rho' = rho + T . n(alpha), T = (20, 20). The geometry and the readings are the same, so
  // the posterior must be too: alpha and its variance equal, rho equal after the same change
  // of frame. (Before the walls' errors were taken as turns about the seen wall, the frame
  // 20 m away gained alpha information that the readings do not hold: the ring's 0.2 m is
  // their only lever.) With first-estimates Jacobians too, since the filter's frame starts at
  // the robot (EkfSlamFilter::origin_): before, their wall, linearised at its first alpha about
  // an origin 20 m away, was not the same (home_like moved 20 m broke, ATE 2-5 -> 4-285 mm).
  const double sigma = 0.008, sigmaAlpha = 0.08;
  OdometryNoiseModel still;
  still.sigmaXyPerM = still.sigmaXyPerRad = still.sigmaXyMin = still.sigmaThetaPerRad = still.sigmaThetaPerM = still.sigmaThetaMin = 0;
  struct Result
  {
    Eigen::Vector2d wall;
    Eigen::Matrix2d covariance;
  };
  const auto run = [&](const Eigen::Vector2d& T, JacobianPoint jacobians) {
    SlamOptions options = wallReadingOptions();
    options.jacobians = jacobians;
    options.initialSigmaXyM = 1e-7;
    options.initialSigmaThetaDeg = 1e-7;
    options.initialSigmaTurnScale = 1e-7;
    options.initialSigmaRangeScale = 1e-9;
    EkfSlamFilter filter(options, still);
    filter.start(Pose2(T.x(), T.y(), 0));
    // The wall x = 2 + T.x, rho = 2 + T . n(0) = 2 + T.x; d rho / d alpha = T . t(0) = T.y.
    results::Landmark wall = wallLandmark(2.0 + T.x(), 0.0, Point2(2.0 + T.x(), T.y() - 0.3),
                                          Point2(2.0 + T.x(), T.y() + 0.3));
    Eigen::Matrix2d J;
    J << 1, T.y(), 0, 1;
    wall.covariance = J * Eigen::Vector2d(0.01 * 0.01, sigmaAlpha * sigmaAlpha).asDiagonal() * J.transpose();
    filter.addMap({wall}, false);
    const std::vector<std::size_t> updates = readWallWhileTurningInPlace(filter, 0, sigma);
    for (std::size_t k = 0; k < updates.size(); ++k) EXPECT_EQ(updates[k], 3u) << "step " << k;
    const results::Landmark l = filter.landmarks().at(0);  // a copy: landmarks() returns by value
    // Back to the first frame: rho = rho' - T . n(alpha), d rho / d rho' = 1, d rho / d alpha = -T . t(alpha).
    const double alpha = l.params.y();
    Eigen::Matrix2d back;
    back << 1, -T.dot(Eigen::Vector2d(-std::sin(alpha), std::cos(alpha))), 0, 1;
    return Result{Eigen::Vector2d(l.params.x() - T.dot(Eigen::Vector2d(std::cos(alpha), std::sin(alpha))), alpha),
                  back * l.covariance * back.transpose()};
  };
  for (const JacobianPoint jacobians : {JacobianPoint::Current, JacobianPoint::FirstEstimates})
  {
    SCOPED_TRACE(jacobians == JacobianPoint::Current ? "current" : "first estimates");
    const Result near = run(Eigen::Vector2d::Zero(), jacobians), far = run(Eigen::Vector2d(20.0, 20.0), jacobians);
    EXPECT_NEAR(far.wall.x(), near.wall.x(), 1e-7);
    EXPECT_NEAR(far.wall.y(), near.wall.y(), 1e-8);
    EXPECT_NEAR(std::sqrt(far.covariance(1, 1)), std::sqrt(near.covariance(1, 1)), 1e-6 * sigmaAlpha);
    EXPECT_NEAR(far.covariance(0, 0), near.covariance(0, 0), 1e-6 * near.covariance(0, 0));
    // Twelve readings 0.08 m apart at most along the wall: alpha stays uncertain (no better
    // than a 1.5-degree sigma), while the wall at the robot's foot is known to a few
    // millimetres.
    EXPECT_GT(std::sqrt(near.covariance(1, 1)), degToRad(1.5));
    EXPECT_LT(std::sqrt(near.covariance(0, 0)), 0.005);
  }
}

TEST(SlamEkfFilter, EveryWallReadingUpdateIsRecordedAsTheFilterUsedIt)
{
  // The wall x = 2 and one reading a step from a transducer mounted at (0.1, 0.05), turned
  // 10 degrees: each update's record (readings.csv, the smoother's range factor) carries the
  // step, the wall's id, that mount, the range and the update's sigma,
  // sqrt(reading sigma^2 + wall_range_std_m^2) = sqrt(0.01^2 + 0.02^2).
  SlamOptions options = wallReadingOptions();
  options.wallRangeStdM = 0.02;
  EkfSlamFilter filter(options, OdometryNoiseModel{});
  filter.start(Pose2(0, 0, 0));
  filter.addMap({wallLandmark(2.0, 0.0, Point2(2.0, -1.0), Point2(2.0, 1.0))}, false);
  std::size_t records = 0;
  for (std::size_t k = 0; k < 3; ++k)
  {
    detect::StepFeatures f;
    f.step = 5 + k;
    f.time = 0.1 * double(k);
    detect::RangeReading r = forwardReading(1.9 - 0.1 * double(k), 0.01);
    r.transducer = Pose2(0.1, 0.05, degToRad(10.0));
    r.wallLobe = degToRad(20.0);
    f.readings = {r};
    const StepReport report = filter.processStep(f, k == 0 ? Eigen::Vector3d::Zero() : Eigen::Vector3d(0.1, 0, 0));
    ASSERT_EQ(report.readings.size(), report.lineUpdates) << "step " << k;
    for (const results::ReadingUpdate& u : report.readings)
    {
      EXPECT_EQ(u.step, f.step);
      EXPECT_EQ(u.time, f.time);
      EXPECT_EQ(u.landmarkId, 0);
      EXPECT_EQ(u.type, results::LandmarkType::Line);
      EXPECT_EQ(u.transducer.x, 0.1);
      EXPECT_EQ(u.transducer.y, 0.05);
      EXPECT_EQ(u.transducer.phi, degToRad(10.0));
      EXPECT_EQ(u.range, r.range);
      EXPECT_NEAR(u.sigma, std::sqrt(0.01 * 0.01 + 0.02 * 0.02), 1e-15);
      ++records;
    }
  }
  EXPECT_EQ(records, 3u);
}

TEST(SlamEkfFilter, TwoPiecesOfOneWallConfirmedInOneStepStartOneLandmark)
{
  // One step, an empty map, every sighting confirming at once (confirmations = 1): the wall
  // y = -1 below the robot is seen as two pieces, x from -1 to -0.2 and from 0.2 to 1 (robot
  // frame = world frame at the start; a triplet line and a motion line of one wall), and the
  // parallel wall y = +1.5 above it as a third. The two pieces lie on one line, 0.4 m apart
  // along it (within line_extent_gap_m) and 0 m off it (within the 0.25 m retrace offset):
  // with join_new_wall_pieces they start one landmark whose extent is their union, x from -1
  // to 1; the wall above, 2.5 m off, stays its own. Without it the two pieces are two
  // landmarks from the same step, which the duplicate merge never joins.
  auto piece = [](double rho, double alpha, double x0, double x1, double y) {
    detect::LineFeature l;
    l.rho = rho;
    l.alpha = alpha;
    l.covariance = Eigen::Vector2d(1e-4, 1e-4).asDiagonal();
    l.endpointA = {x0, y};
    l.endpointB = {x1, y};
    return l;
  };
  detect::StepFeatures f;
  f.lines = {piece(1.0, -kPi / 2, -1.0, -0.2, -1.0), piece(1.0, -kPi / 2, 0.2, 1.0, -1.0),
             piece(1.5, kPi / 2, -0.5, 0.5, 1.5)};
  for (const bool join : {true, false})
  {
    SlamOptions options = featureStreamOptions();
    options.usePoints = false;
    options.confirmations = 1;
    options.joinNewWallPieces = join;
    EkfSlamFilter filter(options, OdometryNoiseModel{});
    filter.start(Pose2(0, 0, 0));
    const StepReport report = filter.processStep(f, Eigen::Vector3d::Zero());
    EXPECT_EQ(report.linesInitialised, join ? 2u : 3u) << "join " << join;
    EXPECT_EQ(report.newWallPiecesJoined, join ? 1u : 0u) << "join " << join;
    std::vector<std::array<double, 3>> below;  // (y, x min, x max) of the lines below
    std::size_t lines = 0;
    for (const auto& l : filter.landmarks())
    {
      if (l.type != results::LandmarkType::Line || !l.extent) continue;
      ++lines;
      const auto& e = *l.extent;
      if (e[0].y < 0)
        below.push_back({e[0].y, std::min(e[0].x, e[1].x), std::max(e[0].x, e[1].x)});
    }
    EXPECT_EQ(lines, join ? 2u : 3u) << "join " << join;
    ASSERT_EQ(below.size(), join ? 1u : 2u) << "join " << join;
    if (join)
    {
      EXPECT_NEAR(below[0][0], -1.0, 1e-6);
      EXPECT_NEAR(below[0][1], -1.0, 1e-6);
      EXPECT_NEAR(below[0][2], 1.0, 1e-6);
    }
  }
}

namespace
{
/// A line feature of the wall x = `x` (robot frame), from y = -halfLength to +halfLength, written
/// (rho, alpha), of covariance diag(1e-4, 1e-4).
detect::LineFeature faceAt(double rho, double alpha, double x, double halfLength)
{
  detect::LineFeature l;
  l.rho = rho;
  l.alpha = alpha;
  l.covariance = Eigen::Vector2d(1e-4, 1e-4).asDiagonal();
  l.endpointA = {x, -halfLength};
  l.endpointB = {x, halfLength};
  return l;
}
}  // namespace

TEST(SlamEkfFilter, ACalibratedTurnScaleIsTheFiltersFirstEstimate)
{
  // [slam] initial_turn_scale = 0.01 (what calibrate measured), sigma 0.001: with nothing
  // sighted the filter only predicts, so a reported turn of 90 degrees is taken as 90 x 1.01 =
  // 90.9 degrees, and s stays 0.01 +- 0.001. With the default prior (mean 0) the turn is taken
  // as reported.
  for (const double prior : {0.01, 0.0})
  {
    SlamOptions options;
    options.initialTurnScale = prior;
    options.initialSigmaTurnScale = 0.001;
    EkfSlamFilter filter(options, exactOdometry());
    filter.start(Pose2(0, 0, 0));
    detect::StepFeatures f;
    f.step = 1;
    filter.processStep(f, Eigen::Vector3d(0, 0, kPi / 2));
    EXPECT_NEAR(filter.robotPose().phi, kPi / 2 * (1 + prior), 1e-12) << prior;
    EXPECT_NEAR(filter.turnScaleError(), prior, 1e-15) << prior;
    EXPECT_NEAR(filter.turnScaleErrorSigma(), 0.001, 1e-15) << prior;
  }
}

TEST(SlamEkfFilter, AWallIsHeardOnlyFromTheSideItWasSeenFrom)
{
  // The face x = 1 of a slab, started by a line feature from the origin (robot frame = world
  // frame, confirmations = 1): seen from x < 1. The robot then moves 2 m on, to x = 2, beyond
  // the slab (odometry exact). A rear sonar's range 1 and a line feature of the plane x = 1
  // behind it both fit the face's line exactly, but a beam does not hear a face through its
  // slab (office seed 9: readings from south of a desk, paired with its north face, turned
  // the face by 3.5 degrees and the robot's heading with it). So the reading updates nothing
  // and the feature pairs with nothing: it starts a wall of its own, the slab's far face,
  // which the duplicate merge does not join to the near one. From the seen side the same
  // range updates the face (the control).
  const auto face = [](double rho, double alpha, double x) { return faceAt(rho, alpha, x, 0.3); };
  SlamOptions options = wallReadingOptions();
  options.usePoints = false;
  options.confirmations = 1;
  const auto started = [&] {
    auto filter = std::make_unique<EkfSlamFilter>(options, exactOdometry());
    filter->start(Pose2(0, 0, 0));
    detect::StepFeatures f;
    f.step = 0;
    f.lines = {face(1.0, 0.0, 1.0)};
    EXPECT_EQ(filter->processStep(f, Eigen::Vector3d::Zero()).linesInitialised, 1u);
    return filter;
  };
  detect::RangeReading reading = forwardReading(1.0);
  reading.wallLobe = degToRad(20.0);
  {
    auto filter = started();
    detect::StepFeatures f;
    f.step = 1;
    f.readings = {reading};
    EXPECT_EQ(filter->processStep(f, Eigen::Vector3d::Zero()).lineUpdates, 1u);
  }
  auto filter = started();
  detect::StepFeatures behind;
  behind.step = 1;
  reading.transducer = Pose2(0, 0, kPi);
  behind.readings = {reading};
  EXPECT_EQ(filter->processStep(behind, Eigen::Vector3d(2.0, 0.0, 0.0)).lineUpdates, 0u);
  detect::StepFeatures seenBehind;
  seenBehind.step = 2;
  seenBehind.lines = {face(1.0, kPi, -1.0)};
  const StepReport report = filter->processStep(seenBehind, Eigen::Vector3d::Zero());
  EXPECT_EQ(report.lineUpdates, 0u);
  EXPECT_EQ(report.linesInitialised, 1u);
  for (const auto& a : report.associations) EXPECT_NE(a.landmarkId, 0);
  EXPECT_EQ(filter->landmarks().size(), 2u);
  // The side is the map's (map.json "facing"): a filter given the face as a saved map refuses
  // the reading from behind too, and takes it when the map does not say (a map from before).
  results::Landmark saved = started()->landmarks().at(0);
  ASSERT_TRUE(saved.facing.has_value());
  EXPECT_NEAR(saved.facing->x, -1.0, 1e-9);
  for (const bool withSide : {true, false})
  {
    if (!withSide) saved.facing.reset();
    EkfSlamFilter reloaded(options, exactOdometry());
    reloaded.start(Pose2(2, 0, 0));
    reloaded.addMap({saved}, false);
    EXPECT_EQ(reloaded.processStep(behind, Eigen::Vector3d::Zero()).lineUpdates, withSide ? 0u : 1u);
  }
}

TEST(SlamEkfFilter, AReadingBeyondAWallsHeardExtentPairsOnlyWhenTheExtentsEndIsOutOfItsBeam)
{
  // A face x = 1 heard from the origin over y in [-0.3, 0.3] (a line feature, robot frame =
  // world frame, confirmations = 1). The robot then moves along it, odometry exact, and a
  // forward sonar (aperture 30 degrees, sigma 1 cm) fires at the face:
  // - from y = 0.45 its foot (1, 0.45) lies 0.15 m beyond the heard end (1, 0.3), and that end
  //   lies 8.5 degrees off the beam's axis, inside its 15-degree half-aperture. If the face ends
  //   there, the echo is the end's: sqrt(1 + 0.15^2) = 1.0112 m, 11 mm long, inside the gate
  //   (the face's rho sigma 1 cm and the reading's: innovation sigma 14 mm). Under
  //   end_out_of_beam it pairs with nothing; within_gap takes it as the face's range.
  // - from y = 0.65 the foot lies 0.35 m beyond, the end 19.3 degrees off the axis, outside the
  //   beam: the echo cannot be the end's, and a range of 1 m (the face going on) pairs under
  //   both rules and grows the extent to the foot.
  const auto face = [](double rho, double alpha, double x) { return faceAt(rho, alpha, x, 0.3); };
  for (const auto rule : {ReadingBeyondExtent::EndOutOfBeam, ReadingBeyondExtent::WithinGap})
  {
    SlamOptions options = wallReadingOptions();
    options.usePoints = false;
    options.confirmations = 1;
    options.readingBeyondExtent = rule;
    const auto updatesFrom = [&](double y, double range, double* extentEnd) {
      EkfSlamFilter filter(options, exactOdometry());
      filter.start(Pose2(0, 0, 0));
      detect::StepFeatures first;
      first.step = 0;
      first.lines = {face(1.0, 0.0, 1.0)};
      EXPECT_EQ(filter.processStep(first, Eigen::Vector3d::Zero()).linesInitialised, 1u);
      detect::StepFeatures f;
      f.step = 1;
      detect::RangeReading reading = forwardReading(range);
      reading.wallLobe = degToRad(20.0);
      f.readings = {reading};
      const std::size_t updates = filter.processStep(f, Eigen::Vector3d(0.0, y, 0.0)).lineUpdates;
      const auto extent = *filter.landmarks().at(0).extent;  // landmarks() is a copy
      *extentEnd = std::max(extent[0].y, extent[1].y);
      return updates;
    };
    const bool endRule = rule == ReadingBeyondExtent::EndOutOfBeam;
    double end = 0;
    EXPECT_EQ(updatesFrom(0.45, std::hypot(1.0, 0.15), &end), endRule ? 0u : 1u) << endRule;
    // (The 11 mm innovation also moves the robot and turns the line, which shifts the grown
    // end by about 2 mm; the end held back stays at 0.3 exactly.)
    EXPECT_NEAR(end, endRule ? 0.3 : 0.45, endRule ? 1e-9 : 5e-3) << endRule;
    EXPECT_EQ(updatesFrom(0.65, 1.0, &end), 1u) << endRule;
    EXPECT_NEAR(end, 0.65, 1e-6) << endRule;
  }
}

TEST(SlamEkfFilter, TheTwoFacesOfASlabAreTiedByItsThickness)
{
  // A partition 0.3 m thick: its face x = 1, 3 m long, started from the origin, and its face
  // x = 1.3, started 2 m on from behind it (robot and odometry exact, each face's feature of
  // covariance diag(1e-4, 1e-4) in (rho, alpha)). A face is heard from its own side only, so
  // they are two walls (SlamEkfFilter.AWallIsHeardOnlyFromTheSideItWasSeenFrom). With
  // slab_max_thickness_m = 0.4 the second, once started, is tied to the first by the prior
  // thickness 0.2 +- 0.1 m: a scalar update of t = x_B - x_A (measured at y = 0, where the
  // walls' directions do not move it), prior variance 1e-4 + 1e-4, so it moves by
  // 2e-4 / (2e-4 + 0.01) x (0.2 - 0.3) = -0.00196 m. A desk 0.7 m deep (beyond 0.4 m and 3
  // sigma) is two walls untied; with the prior off the faces stay 0.3 m apart.
  const auto face = [](double rho, double alpha, double x) { return faceAt(rho, alpha, x, 1.5); };
  const auto run = [&](double maxThickness, double depth, std::size_t& slabs) {
    SlamOptions options = wallReadingOptions();
    options.usePoints = false;
    options.confirmations = 1;
    options.slabMaxThicknessM = maxThickness;
    options.initialSigmaXyM = 1e-7;
    options.initialSigmaThetaDeg = 1e-7;
    EkfSlamFilter filter(options, exactOdometry());
    filter.start(Pose2(0, 0, 0));
    detect::StepFeatures first;
    first.step = 0;
    first.lines = {face(1.0, 0.0, 1.0)};
    slabs = filter.processStep(first, Eigen::Vector3d::Zero()).slabs;
    detect::StepFeatures second;
    second.step = 1;
    second.lines = {face(1.0 - depth, kPi, depth - 1.0)};
    slabs += filter.processStep(second, Eigen::Vector3d(2.0, 0.0, 0.0)).slabs;
    EXPECT_EQ(filter.landmarks().size(), 2u);
    // Where each wall crosses y = 0.
    std::vector<double> x;
    for (const auto& l : filter.landmarks()) x.push_back(l.params.x() / std::cos(l.params.y()));
    return std::abs(x.at(1) - x.at(0));
  };
  std::size_t slabs = 0;
  EXPECT_NEAR(run(0.4, 0.3, slabs), 0.3 - 0.1 * 2e-4 / (2e-4 + 0.01), 2e-5);
  EXPECT_EQ(slabs, 1u);
  EXPECT_NEAR(run(0.0, 0.3, slabs), 0.3, 1e-6);
  EXPECT_EQ(slabs, 0u);
  EXPECT_NEAR(run(0.4, 0.7, slabs), 0.7, 1e-6);
  EXPECT_EQ(slabs, 0u);
}

TEST(SlamEkfFilter, AWallWrittenAboutItsAnchorIsTheSameGaussian)
{
  // wall_anchor changes how the state writes a wall, not what the filter knows: the state
  // holds y = (rho - n(alpha) . a, alpha), a linear change of chart at a given alpha (the
  // anchor a is a constant). The robot drives (3, 1) with the default odometry noise and
  // turns 0.2 rad, then a line feature starts the wall x = 1 ahead of it (confirmations = 1),
  // anchored at start (a = 0) or at that sighting (a = the robot's position, rho's lever
  // 3 m). The new wall's world Gaussian must be the same in both; so must the robot after a
  // reading of the wall updates both: with H' = H A and P' = A^-1 P A^-T for the chart's
  // Jacobian A, H' P' H'^T = H P H^T and the robot's gain P_rl' H_l'^T = P_rl H_l^T. Alpha's
  // update is the same too (A^-1's second row is (0, 1)); rho's differs only at second order
  // (A depends on alpha), a turn of a milliradian over the 3 m lever: below 1e-5 m. With
  // current and first-estimates Jacobians; the observability constraint's least-squares
  // change of H depends on the chart, so it is left out.
  const auto face = [](double rho, double alpha, double x) { return faceAt(rho, alpha, x, 0.5); };
  struct Result
  {
    results::Landmark started, updated;
    Pose2 robot;
    Eigen::Matrix3d robotCovariance;
  };
  const auto run = [&](WallAnchor anchor, JacobianPoint jacobians) {
    SlamOptions options = wallReadingOptions();
    options.usePoints = false;
    options.confirmations = 1;
    options.wallAnchor = anchor;
    options.jacobians = jacobians;
    EkfSlamFilter filter(options, OdometryNoiseModel());
    filter.start(Pose2(0, 0, 0));
    detect::StepFeatures f;
    f.step = 0;
    f.lines = {face(1.0, 0.0, 1.0)};
    EXPECT_EQ(filter.processStep(f, Eigen::Vector3d(3.0, 1.0, 0.2)).linesInitialised, 1u);
    Result r;
    r.started = filter.landmarks().at(0);
    detect::RangeReading reading = forwardReading(0.995, 0.005);
    reading.wallLobe = degToRad(20.0);
    detect::StepFeatures g;
    g.step = 1;
    g.readings = {reading};
    EXPECT_EQ(filter.processStep(g, Eigen::Vector3d(0.0, 0.0, 0.01)).lineUpdates, 1u);
    r.updated = filter.landmarks().at(0);
    r.robot = filter.robotPose();
    r.robotCovariance = filter.robotCovariance();
    return r;
  };
  for (const JacobianPoint jacobians : {JacobianPoint::Current, JacobianPoint::FirstEstimates})
  {
    SCOPED_TRACE(jacobians == JacobianPoint::Current ? "current" : "first estimates");
    const Result start = run(WallAnchor::Start, jacobians), sighting = run(WallAnchor::FirstSighting, jacobians);
    EXPECT_NEAR(sighting.started.params.x(), start.started.params.x(), 1e-12);
    EXPECT_NEAR(sighting.started.params.y(), start.started.params.y(), 1e-12);
    EXPECT_LT((sighting.started.covariance - start.started.covariance).norm(), 1e-12 * start.started.covariance.norm());
    EXPECT_NEAR(sighting.robot.x, start.robot.x, 1e-12);
    EXPECT_NEAR(sighting.robot.y, start.robot.y, 1e-12);
    EXPECT_NEAR(sighting.robot.phi, start.robot.phi, 1e-12);
    EXPECT_LT((sighting.robotCovariance - start.robotCovariance).norm(), 1e-9 * start.robotCovariance.norm());
    EXPECT_NEAR(sighting.updated.params.y(), start.updated.params.y(), 1e-12);
    EXPECT_NEAR(sighting.updated.params.x(), start.updated.params.x(), 1e-5);
    // The reading did update: the wall's rho moved and its variance fell.
    EXPECT_GT(std::abs(start.updated.params.x() - start.started.params.x()), 1e-4);
    EXPECT_LT(start.updated.covariance(0, 0), start.started.covariance(0, 0));
  }
}

TEST(SlamEkfFilter, AWallIsLinearisedAboutWhereItWasHeardNotWhereTheRobotStarted)
{
  // SlamEkfFilter.WallReadingsGiveTheSameWallWhereverTheWorldsOriginIs, with the robot 20 m
  // from its start when it hears the wall (a long drive in: the filter's frame, which starts
  // at the robot, no longer helps). The robot drives (20, 20) exactly, then a saved wall
  // x = 22 (seen over y = 19.7-20.3) is loaded and read while the robot turns in place; the
  // control starts at (20, 20). With first-estimates Jacobians a reading's Jacobian by alpha
  // is taken at the wall's first alpha, and its error grows with the distance along the
  // wall's normal from where the wall is written about to the transducer: written about the
  // start, that is 22 m, and the wall's posterior is not the control's; written about where
  // it was heard (wall_anchor = first_sighting; a saved wall's extent middle), the geometry
  // is the control's, and so is the posterior.
  const double sigma = 0.008, sigmaAlpha = 0.08;
  const auto run = [&](const Eigen::Vector2d& start, WallAnchor anchor, std::size_t& updates) {
    updates = 0;
    SlamOptions options = wallReadingOptions();
    options.jacobians = JacobianPoint::FirstEstimates;
    options.wallAnchor = anchor;
    options.initialSigmaXyM = 1e-7;
    options.initialSigmaThetaDeg = 1e-7;
    options.initialSigmaTurnScale = 1e-7;
    options.initialSigmaRangeScale = 1e-9;
    EkfSlamFilter filter(options, exactOdometry());
    filter.start(Pose2(start.x(), start.y(), 0));
    const Eigen::Vector2d drive = Eigen::Vector2d(20.0, 20.0) - start;
    if (drive.norm() > 0)
    {
      detect::StepFeatures f;
      f.step = 0;
      filter.processStep(f, Eigen::Vector3d(drive.x(), drive.y(), 0.0));
    }
    results::Landmark wall = wallLandmark(22.0, 0.0, Point2(22.0, 19.7), Point2(22.0, 20.3));
    // Known at the robot's foot (22, 20) to 1 cm, its direction to 4.6 degrees:
    // d rho / d alpha there is 20 (the foot's y).
    Eigen::Matrix2d J;
    J << 1, 20.0, 0, 1;
    wall.covariance = J * Eigen::Vector2d(0.01 * 0.01, sigmaAlpha * sigmaAlpha).asDiagonal() * J.transpose();
    filter.addMap({wall}, false);
    for (const std::size_t u : readWallWhileTurningInPlace(filter, 1, sigma)) updates += u;
    return filter.landmarks().at(0);
  };
  const Eigen::Vector2d near(20.0, 20.0), far(0.0, 0.0);
  std::size_t controlUpdates = 0, heardUpdates = 0, startedUpdates = 0;
  const results::Landmark control = run(near, WallAnchor::FirstSighting, controlUpdates);
  const results::Landmark heard = run(far, WallAnchor::FirstSighting, heardUpdates);
  EXPECT_EQ(controlUpdates, 12u);
  EXPECT_EQ(heardUpdates, 12u);
  EXPECT_NEAR(heard.params.x(), control.params.x(), 1e-6);
  EXPECT_NEAR(heard.params.y(), control.params.y(), 1e-8);
  EXPECT_NEAR(std::sqrt(heard.covariance(1, 1)), std::sqrt(control.covariance(1, 1)), 1e-6 * sigmaAlpha);
  // The control is the filter of the test above: the same room, in its frame.
  EXPECT_GT(std::sqrt(control.covariance(1, 1)), degToRad(1.5));
  // Written about the start, the first step's readings turn the wall, and its Jacobian, still
  // at the first alpha over the 22 m lever, no longer predicts the next steps' readings: they
  // fail their gate: only the first step's three update it.
  run(far, WallAnchor::Start, startedUpdates);
  EXPECT_EQ(startedUpdates, 3u);
}

namespace
{
/// Point landmarks updated by their readings alone: no walls, no local match, no merges.
SlamOptions pointReadingOptions()
{
  SlamOptions o;
  o.useLines = false;
  o.localMatch = false;
  o.mergeDuplicates = false;
  o.pointUpdates = PointUpdates::Readings;
  o.pointRangeStdM = 0;  // a reading weighs by its own sigma alone: the figures below
  return o;
}

/// pointReadingOptions() for a point (r = 0) seen by a robot and a range scale known exactly.
SlamOptions knownRobotPointOptions()
{
  SlamOptions o = pointReadingOptions();
  o.pointModel = PointModel::Point;
  o.initialSigmaXyM = 1e-9;
  o.initialSigmaThetaDeg = 1e-9;
  o.initialSigmaRangeScale = 1e-9;
  return o;
}
}  // namespace

TEST(SlamEkfFilter, PointReadingCorrelationTravelCountsALandmarksRecentReadingsAsOne)
{
  // A saved point at (2, 0), the robot at the origin known exactly, one forward reading of it
  // a step (sigma 1 cm, exactly the predicted 2 m, so nothing moves): with
  // point_reading_correlation_travel_m = 0.5 the k-th reading within 0.5 m of travel is
  // taken at k times its variance, sigma 0.01 sqrt(k) (readings.csv's sigma), while the robot
  // stands: 0.01, 0.01414, 0.01732, 0.02. After a step of 0.6 m (the point 1.4 m ahead) the
  // earlier readings lie 0.6 m back, outside the window: 0.01 again. Off (0), every reading
  // keeps its 0.01. Each innovation's bound alone (innovations.csv's bound0_alone) leaves
  // the count out: S - S_alone = (k - 1) 0.01^2, whatever the landmark's covariance is then.
  std::vector<double> countedVariance;  // (bound0^2 - bound0_alone^2) / 4, with the window on
  const auto sigmas = [&countedVariance](double window) {
    SlamOptions options = knownRobotPointOptions();
    options.pointReadingCorrelationTravelM = window;
    EkfSlamFilter filter(options, exactOdometry());
    filter.start(Pose2(0, 0, 0));
    filter.addMap({pointLandmark(2, 0, 0.01)}, false);
    std::vector<double> out;
    for (std::size_t step = 0; step < 5; ++step)
    {
      detect::StepFeatures f;
      f.step = step;
      f.time = 0.1 * double(step);
      const bool moved = step == 4;
      f.readings = {forwardReading(moved ? 1.4 : 2.0)};
      const StepReport report = filter.processStep(f, Eigen::Vector3d(moved ? 0.6 : 0.0, 0, 0));
      EXPECT_EQ(report.pointUpdates, 1u) << step;
      out.push_back(report.readings.empty() ? 0.0 : report.readings[0].sigma);
      if (!report.innovations.empty())
      {
        const results::Innovation& i = report.innovations[0];
        countedVariance.push_back((i.bound2Sigma[0] * i.bound2Sigma[0] -
                                   i.bound2SigmaAlone[0] * i.bound2SigmaAlone[0]) / 4);
      }
    }
    return out;
  };
  const std::vector<double> on = sigmas(0.5);
  const std::vector<double> countedOn = countedVariance;
  countedVariance.clear();
  const std::vector<double> off = sigmas(0.0);
  ASSERT_EQ(on.size(), 5u);
  for (int k = 1; k <= 4; ++k) EXPECT_NEAR(on[std::size_t(k - 1)], 0.01 * std::sqrt(double(k)), 1e-12) << k;
  EXPECT_NEAR(on[4], 0.01, 1e-12);
  for (double s : off) EXPECT_NEAR(s, 0.01, 1e-12);
  ASSERT_EQ(countedOn.size(), 5u);
  for (int k = 1; k <= 4; ++k) EXPECT_NEAR(countedOn[std::size_t(k - 1)], (k - 1) * 1e-4, 1e-12) << k;
  EXPECT_NEAR(countedOn[4], 0.0, 1e-12);
  ASSERT_EQ(countedVariance.size(), 5u);
  for (double v : countedVariance) EXPECT_NEAR(v, 0.0, 1e-12);
}

TEST(SlamEkfFilter, APointReadingIsGatedOnItsOwnVarianceNotOnTheCountedOne)
{
  // The test above's point at (2, 0) (sigma 1 cm), read exactly four times while the robot,
  // known exactly, stands (counted variances 1, 2, 3, 4 x 1e-4): the point's variance along
  // the beam is then 1 / (1e4 (1 + 1 + 1/2 + 1/3 + 1/4)) = 3.243e-5. The fifth reading's own
  // innovation variance is 3.243e-5 + 1e-4 (sigma 11.5 mm), the counted one 3.243e-5 + 5e-4
  // (23.1 mm). 35 mm long is 3.04 of the former and 1.52 of the latter: point_reading_gate =
  // own refuses it at the 1.96-sigma gate (point_reading_chi2_probability 0.95), counted takes it;
  // 15 mm long (1.30 sigma alone) passes both.
  const auto fifthUpdates = [](PointReadingGate gate, double fifth) {
    SlamOptions options = knownRobotPointOptions();
    options.pointReadingGate = gate;
    EkfSlamFilter filter(options, exactOdometry());
    filter.start(Pose2(0, 0, 0));
    filter.addMap({pointLandmark(2, 0, 0.01)}, false);
    std::size_t updates = 0;
    for (std::size_t step = 0; step < 5; ++step)
    {
      detect::StepFeatures f;
      f.step = step;
      f.time = 0.1 * double(step);
      f.readings = {forwardReading(step < 4 ? 2.0 : fifth)};
      updates = filter.processStep(f, Eigen::Vector3d::Zero()).pointUpdates;
      if (step < 4)
      {
        EXPECT_EQ(updates, 1u) << step;
      }
    }
    return updates;
  };
  EXPECT_EQ(fifthUpdates(PointReadingGate::Own, 2.035), 0u);
  EXPECT_EQ(fifthUpdates(PointReadingGate::Counted, 2.035), 1u);
  EXPECT_EQ(fifthUpdates(PointReadingGate::Own, 2.015), 1u);
  EXPECT_EQ(fifthUpdates(PointReadingGate::Counted, 2.015), 1u);
}

TEST(SlamEkfFilter, WithPointReadingsACylinderThickerThanTheLimitIsUpdatedByItsFeatures)
{
  // A saved 0.2 m column centred at (2, 0) (its radius a fitted one) and a 2 cm pole at
  // (0, 2), each known to 1 cm; the robot at the origin facing +x sees both: its forward
  // sonar reads the column's surface at 1.8 m, its left one (transducer facing +y) the pole's
  // at 1.98 m, and TBF gives both surface points as features (1 cm). With point_updates =
  // readings and point_readings_max_radius_m = 0.1 the column is thicker than the limit: its
  // feature updates it (one point feature update) and its reading does not; the pole's
  // reading updates the pole (one reading). Without the limit both readings update and no
  // feature does.
  const auto run = [](double limit) {
    SlamOptions options = pointReadingOptions();
    options.pointReadingsMaxRadiusM = limit;
    EkfSlamFilter filter(options, OdometryNoiseModel{});
    filter.start(Pose2(0, 0, 0));
    results::Landmark column = pointLandmark(2, 0, 0.01), pole = pointLandmark(0, 2, 0.01);
    column.radius = 0.2;
    pole.radius = 0.02;
    filter.addMap({column, pole}, false);
    detect::StepFeatures f;
    f.step = 0;
    f.points = {pointSeen({1.8, 0}, Pose2(0, 0, 0), 0.01)};
    detect::RangeReading left = forwardReading(1.98);
    left.sensor = 1;
    left.transducer = Pose2(0, 0, kPi / 2);
    f.readings = {forwardReading(1.8), left};
    return filter.processStep(f, Eigen::Vector3d::Zero());
  };
  const StepReport limited = run(0.1);
  ASSERT_EQ(limited.readings.size(), 1u);
  EXPECT_EQ(limited.readings[0].landmarkId, 1);  // the pole's
  EXPECT_EQ(limited.pointUpdates, 2u);           // the column's feature and the pole's reading
  const StepReport unlimited = run(0.0);
  EXPECT_EQ(unlimited.readings.size(), 2u);
  EXPECT_EQ(unlimited.pointUpdates, 2u);  // both readings, no feature
}

TEST(SlamEkfFilter, AReadingFarOffItsPredictionCountsForLessUnderHubersWeight)
{
  // A saved wall x = 2 known to 1 cm in rho, the robot at the origin known exactly, a forward
  // reading of sigma 1 cm and no model noise: S = 1e-4 + 1e-4, sqrt(S) = 0.01414 m. The
  // reading lies 3 sqrt(S) beyond the prediction (2.04243 m; the 99.9 % gate lets it in).
  // Plain, rho moves by P / S nu = nu / 2 = 0.02121 m. With reading_huber_sigmas = 1.5 its S
  // is scaled by |nu| / (1.5 sqrt(S)) = 2, so rho moves half as far, 0.01061 m; with k = 4,
  // beyond |nu|, not at all differently. The wall's rho variance falls by P^2 / S'.
  const double sigma = 0.01, nu = 3.0 * std::sqrt(2e-4);
  const auto run = [&](double huber) {
    SlamOptions options = wallReadingOptions();
    options.readingHuberSigmas = huber;
    options.readingChi2Probability = 0.999;
    options.wallRangeStdM = 0;
    options.initialSigmaXyM = 1e-9;
    options.initialSigmaThetaDeg = 1e-9;
    options.initialSigmaRangeScale = 1e-9;
    EkfSlamFilter filter(options, exactOdometry());
    filter.start(Pose2(0, 0, 0));
    results::Landmark wall = wallLandmark(2.0, 0.0, Point2(2.0, -0.3), Point2(2.0, 0.3));
    wall.covariance = Eigen::Vector2d(1e-4, 1e-4).asDiagonal();
    filter.addMap({wall}, false);
    detect::RangeReading r = forwardReading(2.0 + nu, sigma);
    r.wallLobe = degToRad(20.0);
    detect::StepFeatures f;
    f.step = 0;
    f.readings = {r};
    EXPECT_EQ(filter.processStep(f, Eigen::Vector3d::Zero()).lineUpdates, 1u);
    return filter.landmarks().at(0);
  };
  const results::Landmark plain = run(0), weighed = run(1.5), beyond = run(4.0);
  EXPECT_NEAR(plain.params.x() - 2.0, nu / 2, 1e-6);
  EXPECT_NEAR(weighed.params.x() - 2.0, nu / 4, 1e-6);
  EXPECT_NEAR(beyond.params.x(), plain.params.x(), 1e-12);
  EXPECT_NEAR(plain.covariance(0, 0), 1e-4 - 1e-8 / 2e-4, 1e-9);
  EXPECT_NEAR(weighed.covariance(0, 0), 1e-4 - 1e-8 / 4e-4, 1e-9);
}
