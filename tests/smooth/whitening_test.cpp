#include <gtest/gtest.h>
#include "smooth/whitening.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>

using namespace sonarslam::smooth;

// Sigma = [[4, 1.2], [1.2, 1]]: det = 4 - 1.44 = 2.56, Sigma^-1 = [[1, -1.2], [-1.2, 4]] / 2.56.
// For r = (0.5, -0.3): r^T Sigma^-1 r = (0.25 + 2 * 1.2 * 0.15 + 4 * 0.09) / 2.56
//                                     = (0.25 + 0.36 + 0.36) / 2.56 = 0.37890625.
TEST(SmoothWhitening, WhitenedNormIsTheMahalanobisDistanceForANonDiagonalCovariance)
{
  Eigen::Matrix2d covariance;
  covariance << 4.0, 1.2, 1.2, 1.0;
  const Eigen::Vector2d r(0.5, -0.3);
  const Eigen::Matrix2d U = squareRootInformation<2>(covariance);
  EXPECT_NEAR((U * r).squaredNorm(), 0.37890625, 1e-12);
  EXPECT_DOUBLE_EQ(U(1, 0), 0.0) << "U is upper triangular";
  EXPECT_TRUE((U.transpose() * U).isApprox(covariance.inverse(), 1e-12));
}

// The pose_graph_2d example's factor, L of information = L L^T, gives |L r|^2 = r^T L^T L r,
// which is not r^T Sigma^-1 r for this matrix: the test above would fail with it.
TEST(SmoothWhitening, TheCholeskyLowerFactorItselfWouldWhitenWrongly)
{
  Eigen::Matrix2d covariance;
  covariance << 4.0, 1.2, 1.2, 1.0;
  const Eigen::Vector2d r(0.5, -0.3);
  const Eigen::Matrix2d L = Eigen::Matrix2d(covariance.inverse().llt().matrixL());
  EXPECT_GT(std::abs((L * r).squaredNorm() - 0.37890625), 0.01);
}

TEST(SmoothWhitening, ThreeByThreeNonDiagonal)
{
  Eigen::Matrix3d covariance;
  covariance << 0.04, 0.01, 0.002, 0.01, 0.09, -0.003, 0.002, -0.003, 0.01;
  const Eigen::Vector3d r(0.1, -0.2, 0.05);
  const Eigen::Matrix3d U = squareRootInformation<3>(covariance);
  EXPECT_NEAR((U * r).squaredNorm(), r.dot(covariance.inverse() * r), 1e-10);
  EXPECT_TRUE(U.isUpperTriangular());
}

TEST(SmoothWhitening, RejectsCovariancesThatAreNotSymmetricPositiveDefinite)
{
  Eigen::Matrix2d indefinite;
  indefinite << 1.0, 2.0, 2.0, 1.0;  // eigenvalues 3 and -1
  EXPECT_THROW(squareRootInformation<2>(indefinite), std::invalid_argument);
  Eigen::Matrix2d asymmetric;
  asymmetric << 1.0, 0.5, 0.0, 1.0;
  EXPECT_THROW(squareRootInformation<2>(asymmetric), std::invalid_argument);
  Eigen::Matrix2d notANumber = Eigen::Matrix2d::Identity();
  notANumber(0, 0) = std::nan("");
  EXPECT_THROW(squareRootInformation<2>(notANumber), std::invalid_argument);
}
