#pragma once
/// Three members of MRPT's MatrixVectorBase for the 5 x 5 fixed matrix, which
/// CKalmanFilterCapable<5, ...> (EkfSlamFilter's vehicle: x, y, theta and two scale errors)
/// uses and Debian's libmrpt-math 2.5.8 does not export: MRPT compiles those members in its
/// library for the fixed sizes it instantiates (2, 3, 4, 6, 7, 12; not 5), and the header has
/// declarations only. Declared here as explicit specialisations, before any use, and defined
/// in mrpt_fixed_matrix5.cpp as MRPT defines them for the other sizes.

#include <mrpt/math/CMatrixFixed.h>

#include <string>

namespace mrpt::math
{
template <>
double MatrixVectorBase<double, CMatrixFixed<double, 5, 5>>::sum_abs() const;
template <>
std::string MatrixVectorBase<double, CMatrixFixed<double, 5, 5>>::asString() const;
template <>
CMatrixFixed<double, 5, 5> MatrixVectorBase<double, CMatrixFixed<double, 5, 5>>::impl_op_subs(
    const CMatrixFixed<double, 5, 5>& m2) const;
}  // namespace mrpt::math
