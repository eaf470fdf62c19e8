#pragma once
/// A small hand-made result folder in exactly the formats of `sonarslam detect/slam/smooth`,
/// and the true world that goes with it, for the report's tests.

#include <sonarslam/report/true_world.h>

#include <string>

namespace sonarslam::test_support
{
/// A fresh empty folder under the build tree for one test.
std::string freshReportFolder(const std::string& name);

/// Writes `contents` to folder/file.
void writeFile(const std::string& folder, const std::string& file, const std::string& contents);

/// Writes every file a complete result folder holds:
///  - a 4 m x 3 m rectangular loop driven in 8 s: ground_truth.tum, odometry.tum (drifting),
///    ekf.tum and smoother.tum (close to truth);
///  - map.json: 2 points and 2 lines with extents; smoothed_map.json: the same, tighter;
///  - innovations.csv: 4 point and 2 line updates, 11 of their 12 components inside 2 sigma;
///  - ekf_covariance.csv, metrics.json (final EKF error 123.45 / 67.89 mm / 1.2345 deg),
///    detection.json and features.csv (3 points, 1 line in the world frame).
void writeCompleteResultFolder(const std::string& folder);

/// The room of the result folder: 4 walls of a 5 m x 4 m rectangle around the loop and its 4
/// concave corners.
report::TrueWorld roomWorld();

/// The whole text of a file ("" when it cannot be read).
std::string readText(const std::string& path);

bool contains(const std::string& text, const std::string& part);

}  // namespace sonarslam::test_support
