#include <sonarslam/detect/chi_square_quantiles.h>

#include <boost/math/distributions/chi_squared.hpp>

namespace sonarslam::detect
{
namespace
{
double quantile(int dof, double probability)
{
  return boost::math::quantile(boost::math::chi_squared_distribution<double>(dof), probability);
}
}  // namespace

ChiSquareQuantiles::ChiSquareQuantiles(double probability, int tabulated)
    : probability_(probability)
{
  if (!(probability_ > 0.0 && probability_ < 1.0)) return;
  for (int dof = 1; dof <= tabulated; ++dof) table_.push_back(quantile(dof, probability_));
}

double ChiSquareQuantiles::operator()(int dof) const
{
  if (dof >= 1 && static_cast<std::size_t>(dof) <= table_.size()) return table_[dof - 1];
  return quantile(dof, probability_);
}

}  // namespace sonarslam::detect
