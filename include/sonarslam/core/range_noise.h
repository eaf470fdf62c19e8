#pragma once
/// A sonar range reading's noise model, the one the simulator draws from, the detectors and
/// the filter weight with, and `sonarslam calibrate` fits.

#include <cmath>

namespace sonarslam
{
/// The standard deviation of a range reading of `range` metres: a floor (the echo's threshold
/// crossing, the timer's tick) and a part proportional to the range (the speed of sound's
/// spread with the air), independent, so their variances add:
/// sqrt(floor^2 + (fraction range)^2).
/// For doubles and Ceres Jets alike (ceres/jet.h's hypot, found by argument-dependent lookup;
/// `floor` > 0 keeps the derivative finite).
template <typename T>
T rangeSigma(const T& floor, const T& fraction, const T& range)
{
  using std::hypot;
  return hypot(floor, fraction * range);
}

}  // namespace sonarslam
