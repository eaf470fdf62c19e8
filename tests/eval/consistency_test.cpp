// NEES and innovation statistics on hand-computed cases.

#include <sonarslam/eval/consistency.h>

#include <gtest/gtest.h>

#include <random>

using namespace sonarslam;
using namespace sonarslam::eval;

TEST(EvalConsistency, NeesOfAHandComputedError)
{
  // Error (0.1, -0.2, 0.05) against diag(0.01, 0.04, 0.0025): 1 + 1 + 1 = 3.
  const Eigen::Matrix3d P = Eigen::Vector3d(0.01, 0.04, 0.0025).asDiagonal();
  EXPECT_NEAR(poseNees(Pose2(1.1, 0.8, 0.05), P, Pose2(1.0, 1.0, 0.0)), 3.0, 1e-12);
  // The heading error is wrapped: 3.1 vs -3.1 is -0.0832 rad, not 6.2.
  const Eigen::Matrix3d unit = Eigen::Matrix3d::Identity();
  EXPECT_NEAR(poseNees(Pose2(0, 0, 3.1), unit, Pose2(0, 0, -3.1)), std::pow(2 * M_PI - 6.2, 2), 1e-12);
  Eigen::Matrix3d bad = unit;
  bad(2, 2) = -1;
  EXPECT_THROW(poseNees(Pose2(), bad, Pose2()), std::invalid_argument);
}

TEST(EvalConsistency, MeanNeesOfATrajectoryUsesEachPosesOwnCovariance)
{
  // Two poses: the first 0.1 m off in x at variance 0.01 (NEES 1), the second 0.1 m off in x
  // and 0.2 m in y at variances 0.0025 and 0.04 (4 + 1 = 5): mean 3.
  const std::vector<Pose2> truth{Pose2(0, 0, 0), Pose2(1, 0, 0)};
  const std::vector<Pose2> estimate{Pose2(0.1, 0, 0), Pose2(1.1, 0.2, 0)};
  const std::vector<Eigen::Matrix3d> covariance{Eigen::Vector3d(0.01, 1, 1).asDiagonal(),
                                                Eigen::Vector3d(0.0025, 0.04, 1).asDiagonal()};
  EXPECT_NEAR(meanPoseNees(estimate, covariance, truth), 3.0, 1e-12);
  // Lists of different lengths, or none, are refused.
  EXPECT_THROW(meanPoseNees(estimate, {covariance[0]}, truth), std::invalid_argument);
  EXPECT_THROW(meanPoseNees({}, {}, {}), std::invalid_argument);
}

TEST(EvalConsistency, TheTruncatedNormalsRmsIsTheGatedInnovationsOfAConsistentFilter)
{
  // Inside +-1.959964 (95 %): 1 - 2 x 1.959964 x phi(1.959964) / 0.95, phi = 0.0584409:
  // 1 - 0.241136 -> 0.87113. Inside +-1 (68.27 %): 1 - 2 x 0.241971 / 0.682689 -> 0.53956.
  EXPECT_NEAR(truncatedNormalRms(0.95), 0.87113, 1e-4);
  EXPECT_NEAR(truncatedNormalRms(0.682689492), 0.53956, 1e-4);
  // Inside +-2.575829 (99 %): 1 - 2 x 2.575829 x 0.0144600 / 0.99 = 0.924754 -> 0.96164.
  EXPECT_NEAR(truncatedNormalRms(0.99), 0.96164, 1e-4);
  // Draws of N(0, 1) kept inside the 95 % interval: their rms is the formula's.
  std::mt19937 rng(7);
  std::normal_distribution<double> z;
  double sum = 0;
  std::size_t kept = 0;
  for (int i = 0; i < 200000; ++i)
    if (const double v = z(rng); std::abs(v) < 1.959964) sum += v * v, ++kept;
  EXPECT_NEAR(std::sqrt(sum / double(kept)), truncatedNormalRms(0.95), 0.005);
  EXPECT_THROW(truncatedNormalRms(1.0), std::invalid_argument);
  EXPECT_THROW(truncatedNormalRms(0.0), std::invalid_argument);
}

TEST(EvalConsistency, ChiSquareBoundsOfTheMean)
{
  // One 3-dof sample: the classic 95% two-sided interval [0.216, 9.348].
  const auto one = meanChiSquareBounds95(1, 3);
  EXPECT_NEAR(one.first, 0.2158, 1e-3);
  EXPECT_NEAR(one.second, 9.3484, 1e-3);
  // 50 runs (Bar-Shalom's example size): chi2(150) / 50 -> [2.36, 3.72].
  const auto fifty = meanChiSquareBounds95(50, 3);
  EXPECT_NEAR(fifty.first, 2.36, 0.01);
  EXPECT_NEAR(fifty.second, 3.72, 0.01);
}

TEST(EvalConsistency, SamplesFromTheRightGaussianAreConsistent)
{
  // Errors drawn from the covariance the filter claims: the NEES mean must be near 3 and
  // about 95% of the steps inside the per-step interval (a property of a consistent filter).
  std::mt19937 rng(1);
  std::normal_distribution<double> n(0, 1);
  const Eigen::Matrix3d P = Eigen::Vector3d(0.04, 0.01, 0.001).asDiagonal();
  std::vector<double> nees;
  for (int i = 0; i < 4000; ++i)
    nees.push_back(poseNees(Pose2(0.2 * n(rng), 0.1 * n(rng), std::sqrt(0.001) * n(rng)), P, Pose2()));
  const NeesSummary s = summariseNees(nees);
  EXPECT_GT(s.mean, s.lowerBound);
  EXPECT_LT(s.mean, s.upperBound);
  EXPECT_NEAR(s.fractionInsideStepBounds, 0.95, 0.015);
}

TEST(EvalConsistency, FractionOfInnovationsInsideTheirBounds)
{
  // Components: 0.1 <= 0.2 in, 0.3 > 0.2 out, -0.1 in, 0.5 <= 0.5 in (the bound is inclusive).
  const double f = fractionWithinBounds({{0.1, 0.3}, {-0.1, 0.5}}, {{0.2, 0.2}, {0.2, 0.5}});
  EXPECT_DOUBLE_EQ(f, 0.75);
  EXPECT_THROW(fractionWithinBounds({{0, 0}}, {}), std::invalid_argument);
}
