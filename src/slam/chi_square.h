#pragma once
/// Chi-square quantiles for the association gates.

namespace sonarslam::slam
{
/// The value below which a chi-square variable with `dof` degrees of freedom falls with
/// probability `probability` (Boost.Math's exact inverse CDF).
double chiSquareQuantile(double probability, int dof);

}  // namespace sonarslam::slam
