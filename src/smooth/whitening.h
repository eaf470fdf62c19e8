#pragma once
/// Whitening of residuals by the square root of their information matrix.

#include <Eigen/Core>

namespace sonarslam::smooth
{
/// The upper-triangular U with U^T U = covariance^-1, so that the whitened residual U r has
/// squared norm r^T covariance^-1 r (the Mahalanobis distance that least squares minimises).
///
/// It is the TRANSPOSE of the Cholesky factor L of the information matrix (information =
/// L L^T). Ceres's pose_graph_2d example whitens with L itself; |L r|^2 = r^T L^T L r, which
/// differs from r^T L L^T r whenever the information matrix is not diagonal.
///
/// Throws std::invalid_argument when `covariance` is not symmetric positive definite.
template <int N>
Eigen::Matrix<double, N, N> squareRootInformation(const Eigen::Matrix<double, N, N>& covariance);

extern template Eigen::Matrix<double, 2, 2> squareRootInformation<2>(const Eigen::Matrix<double, 2, 2>&);
extern template Eigen::Matrix<double, 3, 3> squareRootInformation<3>(const Eigen::Matrix<double, 3, 3>&);

/// True when `matrix` is symmetric (to a relative 1e-9) and positive definite.
template <int N>
bool isSymmetricPositiveDefinite(const Eigen::Matrix<double, N, N>& matrix);

extern template bool isSymmetricPositiveDefinite<2>(const Eigen::Matrix<double, 2, 2>&);
extern template bool isSymmetricPositiveDefinite<3>(const Eigen::Matrix<double, 3, 3>&);

}  // namespace sonarslam::smooth
