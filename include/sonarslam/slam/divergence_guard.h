#pragma once
/// The check that stops a run when the filter's Gaussian stops being one.

#include <sonarslam/slam/jcbb.h>
#include <sonarslam/slam/slam_records.h>

#include <Eigen/Core>
#include <cstddef>

namespace sonarslam::slam
{
/// How thoroughly to check.
enum class HealthCheck
{
  /// O(n): finite mean, finite positive diagonal, definite robot block and landmark blocks.
  Quick,
  /// O(n^3) in addition: every entry finite, symmetric within the tolerance, and the whole
  /// matrix positive definite (an LDLT factorisation with no pivot below -1e-9 of the largest
  /// diagonal entry: round-off on a nearly singular SLAM covariance is tolerated).
  Full
};

/// Throws DivergenceError naming `step` and `time` and what is wrong when the state is not
/// finite or the covariance is not symmetric positive definite. `symmetryTolerance` is
/// relative to the largest diagonal entry. The state is `vehicleSize` vehicle entries (the
/// pose first) followed by two per landmark.
void checkFilterHealth(const Eigen::Ref<const Eigen::VectorXd>& state, StateCovarianceRef covariance,
                       std::size_t step, double time, double symmetryTolerance, HealthCheck depth,
                       Eigen::Index vehicleSize = 3);

}  // namespace sonarslam::slam
