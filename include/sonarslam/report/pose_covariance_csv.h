#pragma once
/// ekf_covariance.csv: the filter's robot pose covariance after every step,
/// `step,time,pxx,pxy,pxt,pyy,pyt,ptt` (metres and radians).

#include <string>
#include <vector>

namespace sonarslam::report
{
/// The robot pose covariance of one step (upper triangle of the 3x3 matrix over x, y, theta).
struct PoseCovarianceRow
{
  std::size_t step = 0;
  double time = 0;
  double pxx = 0, pxy = 0, pxt = 0, pyy = 0, pyt = 0, ptt = 0;
};

/// Reads ekf_covariance.csv (columns found by name). Throws ReportInputError naming file, line
/// and column for a missing column, a non-number or a negative variance.
std::vector<PoseCovarianceRow> readPoseCovariances(const std::string& path);

}  // namespace sonarslam::report
