// Joint compatibility branch and bound on hand-built cases (Neira and Tardos 2001).

#include <sonarslam/core/angle.h>
#include "slam/chi_square.h"
#include "slam/jcbb.h"

#include <gtest/gtest.h>

using namespace sonarslam;
using namespace sonarslam::slam;

namespace
{
// Robot at the origin facing +x with a large, uncorrelated position uncertainty (0.3 m) and a
// tiny heading one; point landmarks known to 1 cm. Every prediction then shares the robot's
// position error: the innovations of a correct set of pairings move together.
struct PointScene
{
  StateCovariance P;
  std::vector<LandmarkPrediction> predictions;

  explicit PointScene(const std::vector<Vector2>& landmarks)
  {
    const Eigen::Index n = 3 + 2 * Eigen::Index(landmarks.size());
    P = StateCovariance::Zero(n, n);
    P(0, 0) = P(1, 1) = 0.3 * 0.3;
    P(2, 2) = 1e-8;
    for (std::size_t j = 0; j < landmarks.size(); ++j)
    {
      const Eigen::Index o = 3 + 2 * Eigen::Index(j);
      P(o, o) = P(o + 1, o + 1) = 1e-4;
      predictions.push_back({j, results::LandmarkType::Point, std::size_t(o), predictPoint(Vector3::Zero(), landmarks[j])});
    }
  }
};

Measurement pointAt(double x, double y)
{
  return {results::LandmarkType::Point, Vector2(x, y), Matrix2::Identity() * 1e-4};
}

// Nearest neighbour: each measurement independently takes the individually compatible
// prediction at the smallest Mahalanobis distance.
std::vector<std::optional<std::size_t>> nearestNeighbour(const AssociationProblem& problem, double gate)
{
  std::vector<std::optional<std::size_t>> out(problem.measurements().size());
  for (std::size_t i = 0; i < out.size(); ++i)
  {
    double best = gate;
    for (std::size_t j = 0; j < problem.predictions().size(); ++j)
      if (problem.allowed(i, j) && problem.individualDistance(i, j) < best)
      {
        best = problem.individualDistance(i, j);
        out[i] = j;
      }
  }
  return out;
}
}  // namespace

TEST(SlamJcbb, FindsTheJointlyConsistentPairingWhereNearestNeighbourFails)
{
  // Landmarks A (2, 0) and B (2, 0.5). The robot is really 0.3 m to the right of where it
  // thinks (y = -0.3), so it measures A at (2, 0.3) and B at (2, 0.8). The first measurement is
  // nearer B (0.2 m) than A (0.3 m): nearest neighbour pairs both with B. Only A-B explains both
  // with one common robot error, which JCBB finds (joint distance ~0: the shift is shared).
  PointScene scene({{2.0, 0.0}, {2.0, 0.5}});
  AssociationProblem problem({pointAt(2.0, 0.3), pointAt(2.0, 0.8)}, scene.predictions, scene.P);
  const double gate = chiSquareQuantile(0.95, 2);

  const auto nn = nearestNeighbour(problem, gate);
  ASSERT_TRUE(nn[0].has_value());
  EXPECT_EQ(*nn[0], 1u);  // wrong: measurement 0 is landmark A
  ASSERT_TRUE(nn[1].has_value());
  EXPECT_EQ(*nn[1], 1u);

  const JcbbResult jcbb = jointCompatibilityBranchAndBound(problem, {0.95, 0.95});
  ASSERT_EQ(jcbb.pairings, 2u);
  EXPECT_EQ(*jcbb.pairing[0], 0u);
  EXPECT_EQ(*jcbb.pairing[1], 1u);
  // Both innovations are (0, 0.3): exactly a shift the robot covariance allows.
  EXPECT_LT(jcbb.jointDistance, 2.0);
}

TEST(SlamJcbb, JointGateRejectsASetThatPassesIndividually)
{
  // Landmarks 3 m apart. The measurements put A 0.3 m left and B 0.3 m right of their
  // predictions: each is individually plausible (d2 ~ 1 against the 0.3 m robot sigma), but
  // one robot position cannot shift them in opposite directions, and the landmarks and the
  // sensor are good to 1 cm, so the pair is jointly incompatible.
  PointScene scene({{2.0, -1.5}, {2.0, 1.5}});
  AssociationProblem problem({pointAt(2.0, -1.2), pointAt(2.0, 1.2)}, scene.predictions, scene.P);
  const double individualGate = chiSquareQuantile(0.95, 2);
  EXPECT_LT(problem.individualDistance(0, 0), individualGate);
  EXPECT_LT(problem.individualDistance(1, 1), individualGate);
  EXPECT_GT(problem.jointDistance({{0, 0}, {1, 1}}), chiSquareQuantile(0.95, 4));

  const JcbbResult jcbb = jointCompatibilityBranchAndBound(problem, {0.95, 0.95});
  EXPECT_EQ(jcbb.pairings, 1u);
  EXPECT_LT(jcbb.jointDistance, individualGate);
}

TEST(SlamJcbb, NeverUsesALandmarkTwiceAndRespectsVetoes)
{
  // Two measurements both near the single landmark: at most one may pair with it.
  PointScene scene({{2.0, 0.0}});
  AssociationProblem problem({pointAt(2.0, 0.01), pointAt(2.0, -0.01)}, scene.predictions, scene.P);
  EXPECT_EQ(jointCompatibilityBranchAndBound(problem, {0.95, 0.95}).pairings, 1u);
  problem.forbid(0, 0);
  problem.forbid(1, 0);
  EXPECT_EQ(jointCompatibilityBranchAndBound(problem, {0.95, 0.95}).pairings, 0u);
}

TEST(SlamJcbb, LineAnglesAreComparedWrapped)
{
  // A wall behind the robot predicted at alpha = -179.5 deg, measured at 179.5 deg: 1 degree
  // apart, so they pair; an unwrapped difference (359 degrees) would reject them.
  StateCovariance P = StateCovariance::Identity(5, 5) * 1e-4;
  const Vector2 worldLine(1.0, degToRad(-179.5));
  std::vector<LandmarkPrediction> predictions{
      {0, results::LandmarkType::Line, 3, predictLine(Vector3::Zero(), worldLine)}};
  const Measurement m{results::LandmarkType::Line, Vector2(1.0, degToRad(179.5)),
                      Eigen::Vector2d(1e-4, std::pow(degToRad(1.0), 2)).asDiagonal()};
  AssociationProblem problem({m}, predictions, P);
  EXPECT_NEAR(problem.innovation(0, 0).y(), degToRad(-1.0), 1e-9);
  EXPECT_EQ(jointCompatibilityBranchAndBound(problem, {0.95, 0.95}).pairings, 1u);
}

TEST(SlamJcbb, PointsNeverPairWithLines)
{
  StateCovariance P = StateCovariance::Identity(5, 5) * 1e-2;
  std::vector<LandmarkPrediction> predictions{
      {0, results::LandmarkType::Line, 3, predictLine(Vector3::Zero(), Vector2(1.0, 0.0))}};
  // A point measurement whose numbers equal the line's (rho, alpha) = (1, 0).
  AssociationProblem problem({pointAt(1.0, 0.0)}, predictions, P);
  EXPECT_FALSE(problem.allowed(0, 0));
  EXPECT_EQ(jointCompatibilityBranchAndBound(problem, {0.95, 0.95}).pairings, 0u);
}

TEST(SlamChiSquare, QuantilesMatchTables)
{
  // Standard table values: chi2(0.95, 2) = 5.991, chi2(0.95, 4) = 9.488, chi2(0.975, 3) = 9.348.
  EXPECT_NEAR(chiSquareQuantile(0.95, 2), 5.991, 1e-3);
  EXPECT_NEAR(chiSquareQuantile(0.95, 4), 9.488, 1e-3);
  EXPECT_NEAR(chiSquareQuantile(0.975, 3), 9.348, 1e-3);
  EXPECT_THROW(chiSquareQuantile(1.0, 2), std::invalid_argument);
}

TEST(SlamChiSquare, ARememberedQuantileIsTheOneAskedFor)
{
  // The quantiles are remembered per (probability, dof): asked again, in another order and
  // between others, each is the table's value still (chi2(0.99, 1) = 6.635, chi2(0.95, 1) =
  // 3.841), never a neighbour's of the same probability or dof.
  for (int round = 0; round < 2; ++round)
  {
    EXPECT_NEAR(chiSquareQuantile(0.95, 1), 3.841, 1e-3);
    EXPECT_NEAR(chiSquareQuantile(0.95, 2), 5.991, 1e-3);
    EXPECT_NEAR(chiSquareQuantile(0.99, 1), 6.635, 1e-3);
    EXPECT_NEAR(chiSquareQuantile(0.95, 4), 9.488, 1e-3);
  }
  // More distinct gates than it keeps (256): still each one's own value.
  for (int dof = 1; dof <= 300; ++dof) ASSERT_GT(chiSquareQuantile(0.9, dof + 1), chiSquareQuantile(0.9, dof)) << dof;
  EXPECT_NEAR(chiSquareQuantile(0.95, 2), 5.991, 1e-3);
}
