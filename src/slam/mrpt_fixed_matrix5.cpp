#include "slam/mrpt_fixed_matrix5.h"

#include <Eigen/Dense>

#include <sstream>

namespace mrpt::math
{
template <>
double MatrixVectorBase<double, CMatrixFixed<double, 5, 5>>::sum_abs() const
{
  return mvbDerived().asEigen().array().abs().sum();
}

template <>
std::string MatrixVectorBase<double, CMatrixFixed<double, 5, 5>>::asString() const
{
  std::stringstream s;
  s << mvbDerived().asEigen();
  return s.str();
}

template <>
CMatrixFixed<double, 5, 5> MatrixVectorBase<double, CMatrixFixed<double, 5, 5>>::impl_op_subs(
    const CMatrixFixed<double, 5, 5>& m2) const
{
  CMatrixFixed<double, 5, 5> difference;
  difference.asEigen() = mvbDerived().asEigen() - m2.asEigen();
  return difference;
}
}  // namespace mrpt::math
