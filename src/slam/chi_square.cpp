#include "slam/chi_square.h"

#include <boost/math/distributions/chi_squared.hpp>
#include <stdexcept>
#include <vector>

namespace sonarslam::slam
{
double chiSquareQuantile(double probability, int dof)
{
  if (dof < 1) throw std::invalid_argument("chi-square quantile: dof must be at least 1");
  if (!(probability > 0.0 && probability < 1.0))
    throw std::invalid_argument("chi-square quantile: probability must lie in (0, 1)");
  // The filter asks for the same few gates (its options' probabilities, dof 1 to about 2 x
  // a step's features) for every pairing, merge candidate and reading: boost's inverse of
  // the incomplete gamma took a third of a filter step (bench_filter_step at 100 landmarks).
  // Each thread keeps the values it computed, exactly as computed.
  struct Entry
  {
    double probability;
    int dof;
    double quantile;
  };
  thread_local std::vector<Entry> known;
  for (const Entry& e : known)
    if (e.probability == probability && e.dof == dof) return e.quantile;
  const double q = boost::math::quantile(boost::math::chi_squared_distribution<double>(dof), probability);
  if (known.size() >= 256) known.clear();  // a bound for a caller that sweeps probabilities
  known.push_back({probability, dof, q});
  return q;
}

}  // namespace sonarslam::slam
