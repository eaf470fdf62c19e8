#include "slam/chi_square.h"

#include <boost/math/distributions/chi_squared.hpp>
#include <stdexcept>

namespace sonarslam::slam
{
double chiSquareQuantile(double probability, int dof)
{
  if (dof < 1) throw std::invalid_argument("chi-square quantile: dof must be at least 1");
  if (!(probability > 0.0 && probability < 1.0))
    throw std::invalid_argument("chi-square quantile: probability must lie in (0, 1)");
  return boost::math::quantile(boost::math::chi_squared_distribution<double>(dof), probability);
}

}  // namespace sonarslam::slam
