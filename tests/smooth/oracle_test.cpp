#include "hand_made_world.h"

#include <gtest/gtest.h>
#include <sonarslam/smooth/oracle_association.h>
#include <sonarslam/smooth/smoother.h>

#include <map>

using namespace sonarslam;
using namespace sonarslam::smooth;
using namespace sonarslam::smooth::testing;

namespace
{
/// A noise-free log of the square loop in the hand-made room: exact odometry and exact
/// observations, with the associations an EKF might have made: reflectors 0 and 1 merged into
/// one landmark (id 0) from step 10 on. Initial poses drifted, as an EKF's would be.
struct NoiseFreeRun
{
  std::vector<Pose2> truth = squareLoop();
  TrueFeatures world = handMadeRoom();
  SmootherInput ekfProblem;
  std::size_t mergedRows = 0;

  NoiseFreeRun()
  {
    ekfProblem.odometry = truth;
    for (std::size_t i = 0; i < truth.size(); ++i)
      ekfProblem.initialPoses.push_back(
          {truth[i].x + 0.01 * i, truth[i].y + 0.005 * i, truth[i].phi + degToRad(0.5) * i});
    ekfProblem.initialPoses[0] = truth[0];
    ekfProblem.associations = exactObservations(truth, world);
    for (auto& a : ekfProblem.associations)
      if (a.type == results::LandmarkType::Point && a.landmarkId == 1 && a.step >= 10)
        a.landmarkId = 0, ++mergedRows;
    std::map<int, bool> seen;
    for (const auto& a : ekfProblem.associations)
    {
      if (seen[a.landmarkId] || (a.type == results::LandmarkType::Point && a.landmarkId == 1 && a.step >= 10))
        continue;
      seen[a.landmarkId] = true;
      results::Landmark l;
      l.id = a.landmarkId;
      l.type = a.type;
      const Pose2& p = ekfProblem.initialPoses[a.step];
      if (a.type == results::LandmarkType::Point)
        l.params = {p.x + std::cos(p.phi) * a.measurement[0] - std::sin(p.phi) * a.measurement[1],
                    p.y + std::sin(p.phi) * a.measurement[0] + std::cos(p.phi) * a.measurement[1]};
      else
        l.params = normalisedLine(a.measurement[0] + p.x * std::cos(a.measurement[1] + p.phi) +
                                      p.y * std::sin(a.measurement[1] + p.phi),
                                  a.measurement[1] + p.phi);
      ekfProblem.landmarks.push_back(l);
    }
  }
};
}  // namespace

TEST(SmoothOracle, MatchesEveryExactObservationToItsTrueFeature)
{
  const NoiseFreeRun run;
  const OracleAssociations oracle = assignTrueAssociations(
      run.ekfProblem.associations, run.truth, run.ekfProblem.initialPoses, run.world, {});
  EXPECT_EQ(oracle.unmatched, 0u);
  EXPECT_EQ(oracle.associations.size(), run.ekfProblem.associations.size());
  // Every row whose EKF label was merged into reflector 0 belongs to reflector 1 really.
  EXPECT_EQ(oracle.associationErrors, run.mergedRows);
  EXPECT_EQ(oracle.duplicatedLandmarks, 0u);
  const auto truthRows = exactObservations(run.truth, run.world);
  for (std::size_t i = 0; i < truthRows.size(); ++i)
  {
    const int expected = truthRows[i].type == results::LandmarkType::Point
                             ? truthRows[i].landmarkId
                             : static_cast<int>(run.world.pointReflectors.size()) + truthRows[i].landmarkId - 100;
    EXPECT_EQ(oracle.associations[i].landmarkId, expected) << "row " << i;
  }
  EXPECT_EQ(oracle.landmarks.size(), run.world.pointReflectors.size() + run.world.walls.size());
}

// With exact data the oracle's problem is consistent, so its optimum is the truth; the EKF's
// merged landmark makes its problem inconsistent, so its optimum is not.
TEST(SmoothOracle, RecoversTheTruthOnANoiseFreeLogWhereTheEkfAssociationsDoNot)
{
  const NoiseFreeRun run;
  SmootherOptions options;
  options.functionTolerance = options.gradientTolerance = options.parameterTolerance = 1e-14;
  const SmootherResult ekf = smoothRun(run.ekfProblem, options);
  EXPECT_GT(worstPositionError(ekf.poses, run.truth), 1e-3);

  const OracleAssociations oracle = assignTrueAssociations(
      run.ekfProblem.associations, run.truth, run.ekfProblem.initialPoses, run.world, {});
  SmootherInput oracleProblem = run.ekfProblem;
  oracleProblem.associations = oracle.associations;
  oracleProblem.landmarks = oracle.landmarks;
  const SmootherResult result = smoothRun(oracleProblem, options);
  EXPECT_LT(result.summary.finalCost, 1e-12);
  EXPECT_LT(worstPositionError(result.poses, run.truth), 1e-6);
  for (std::size_t i = 0; i < result.landmarks.size(); ++i)
    if (result.landmarks[i].type == results::LandmarkType::Point)
    {
      const Point2& p = run.world.pointReflectors[oracle.trueFeatureIndex[i]];
      EXPECT_NEAR(result.landmarks[i].params[0], p.x, 1e-6);
      EXPECT_NEAR(result.landmarks[i].params[1], p.y, 1e-6);
    }
}

// Reflector 2's rows split between its own EKF landmark and a second one from step 12 on: the
// map holds it twice (one duplicate), but every row still points at its landmark's feature.
TEST(SmoothOracle, CountsLandmarksTheEkfMappedTwice)
{
  const NoiseFreeRun run;
  std::vector<results::Association> rows = run.ekfProblem.associations;
  for (auto& a : rows)
    if (a.type == results::LandmarkType::Point && a.landmarkId == 2 && a.step >= 12) a.landmarkId = 50;
  const OracleAssociations oracle =
      assignTrueAssociations(rows, run.truth, run.ekfProblem.initialPoses, run.world, {});
  EXPECT_EQ(oracle.duplicatedLandmarks, 1u);
  EXPECT_EQ(oracle.associationErrors, run.mergedRows) << "the split adds no wrong row";
}

TEST(SmoothOracle, FalseDetectionsAreLeftOut)
{
  const NoiseFreeRun run;
  std::vector<results::Association> rows = run.ekfProblem.associations;
  results::Association ghost = rows.front();
  ghost.type = results::LandmarkType::Point;
  ghost.measurement = {0.4, -0.6};  // (0.4, -0.6) from (0, 0): nowhere near a reflector
  rows.push_back(ghost);
  const OracleAssociations oracle =
      assignTrueAssociations(rows, run.truth, run.ekfProblem.initialPoses, run.world, {});
  EXPECT_EQ(oracle.unmatched, 1u);
  EXPECT_EQ(oracle.associations.size(), rows.size() - 1);
}

// Exact wall readings of the noise-free loop, those of wall 1 labelled wall 0 from step 10 on
// (an EKF association error), and exact point readings of reflector 2 from a transducer
// looking at it: the oracle gives each reading its true feature's id and counts the mislabelled
// ones; a reading of nothing (a range no feature explains) is unmatched. Wall 2 has no
// feature (its rows are left out): its readings give it a landmark, where the EKF's is.
TEST(SmoothOracle, RelabelsEveryExactReadingWithItsTrueFeature)
{
  const NoiseFreeRun run;
  std::vector<results::Association> features;
  for (const auto& a : run.ekfProblem.associations)
    if (a.landmarkId != 102) features.push_back(a);
  OracleAssociations oracle =
      assignTrueAssociations(features, run.truth, run.ekfProblem.initialPoses, run.world, {});
  ASSERT_EQ(oracle.landmarks.size(), run.world.pointReflectors.size() + run.world.walls.size() - 1);
  std::vector<results::ReadingUpdate> readings = exactWallReadings(run.truth, run.world, 0.0, 0.01);
  std::size_t mislabelled = 0;
  for (auto& r : readings)
    if (r.landmarkId == 101 && r.step >= 10) r.landmarkId = 100, ++mislabelled;
  ASSERT_GT(mislabelled, 0u);
  const std::size_t wallReadings = readings.size();
  const Point2 reflector = run.world.pointReflectors[2];
  for (std::size_t step = 0; step < run.truth.size(); ++step)
  {
    const Pose2& p = run.truth[step];
    results::ReadingUpdate r;
    r.step = step;
    r.landmarkId = 2;
    r.type = results::LandmarkType::Point;
    // A transducer at the robot's centre, its axis on the reflector.
    r.transducer = Pose2(0, 0, wrapToPi(std::atan2(reflector.y - p.y, reflector.x - p.x) - p.phi));
    r.range = std::hypot(reflector.x - p.x, reflector.y - p.y);
    r.sigma = 0.01;
    readings.push_back(r);
  }
  results::ReadingUpdate nothing = readings.front();
  nothing.range = 40.0;
  readings.push_back(nothing);

  const OracleReadings relabelled =
      assignTrueReadings(readings, run.truth, run.world, {}, oracle, run.ekfProblem.landmarks);
  EXPECT_EQ(relabelled.unmatched, 1u);
  EXPECT_EQ(relabelled.withoutLandmark, 0u);
  EXPECT_EQ(relabelled.landmarksAdded, 1u);
  ASSERT_EQ(oracle.landmarks.size(), run.world.pointReflectors.size() + run.world.walls.size());
  const results::Landmark& added = oracle.landmarks.back();
  EXPECT_EQ(added.id, static_cast<int>(run.world.pointReflectors.size()) + 2);
  EXPECT_EQ(added.type, results::LandmarkType::Line);
  for (const auto& l : run.ekfProblem.landmarks)
    if (l.id == 102)
    {
      EXPECT_EQ(added.params, l.params);
    }
  EXPECT_EQ(relabelled.associationErrors, mislabelled);
  ASSERT_EQ(relabelled.readings.size(), readings.size() - 1);
  const std::vector<results::ReadingUpdate> truthRows = exactWallReadings(run.truth, run.world, 0.0, 0.01);
  const int walls = static_cast<int>(run.world.pointReflectors.size()) - 100;
  for (std::size_t i = 0; i < wallReadings; ++i)
    EXPECT_EQ(relabelled.readings[i].landmarkId, truthRows[i].landmarkId + walls) << "reading " << i;
  for (std::size_t i = wallReadings; i < relabelled.readings.size(); ++i)
    EXPECT_EQ(relabelled.readings[i].landmarkId, 2) << "reading " << i;
}
