#pragma once
/// The chi-square quantiles the line detectors' residual tests compare with, computed once.

#include <vector>

namespace sonarslam::detect
{
/// Quantiles of the chi-square distribution at one probability (boost::math::quantile), for
/// 1 to `tabulated` degrees of freedom computed at construction, beyond that on demand. A
/// residual test asks for the same few values at every fit (a triplet line has 1 degree of
/// freedom), and each boost evaluation inverts the incomplete gamma function: about 5 % of a
/// whole step's time on home_like before this table.
class ChiSquareQuantiles
{
 public:
  /// `probability` in (0, 1); at 1 or above nothing is tabulated (every residual passes: the
  /// detectors skip the test).
  explicit ChiSquareQuantiles(double probability, int tabulated = 32);

  /// The quantile for `dof` >= 1 degrees of freedom: exactly what boost::math::quantile gives.
  double operator()(int dof) const;

  double probability() const { return probability_; }

 private:
  double probability_;
  std::vector<double> table_;  ///< [dof - 1]
};

}  // namespace sonarslam::detect
