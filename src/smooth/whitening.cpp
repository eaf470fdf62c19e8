#include "smooth/whitening.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <sstream>
#include <stdexcept>

namespace sonarslam::smooth
{
template <int N>
bool isSymmetricPositiveDefinite(const Eigen::Matrix<double, N, N>& matrix)
{
  if (!matrix.allFinite()) return false;
  const double scale = matrix.cwiseAbs().maxCoeff();
  if (!((matrix - matrix.transpose()).cwiseAbs().maxCoeff() <= 1e-9 * scale)) return false;
  const Eigen::LLT<Eigen::Matrix<double, N, N>> cholesky(matrix);
  return cholesky.info() == Eigen::Success;
}

template <int N>
Eigen::Matrix<double, N, N> squareRootInformation(const Eigen::Matrix<double, N, N>& covariance)
{
  if (!isSymmetricPositiveDefinite<N>(covariance))
  {
    std::ostringstream msg;
    msg << "covariance is not symmetric positive definite:\n" << covariance;
    throw std::invalid_argument(msg.str());
  }
  const Eigen::Matrix<double, N, N> information = covariance.inverse();
  const Eigen::LLT<Eigen::Matrix<double, N, N>> cholesky(information);
  if (cholesky.info() != Eigen::Success)
    throw std::invalid_argument("information matrix is not positive definite");
  // information = L L^T, so U = L^T gives U^T U = information.
  return cholesky.matrixU();
}

template Eigen::Matrix<double, 2, 2> squareRootInformation<2>(const Eigen::Matrix<double, 2, 2>&);
template Eigen::Matrix<double, 3, 3> squareRootInformation<3>(const Eigen::Matrix<double, 3, 3>&);
template bool isSymmetricPositiveDefinite<2>(const Eigen::Matrix<double, 2, 2>&);
template bool isSymmetricPositiveDefinite<3>(const Eigen::Matrix<double, 3, 3>&);

}  // namespace sonarslam::smooth
