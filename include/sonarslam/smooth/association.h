#pragma once
/// The observations the EKF used, with the landmark each was associated with.

#include <sonarslam/smooth/landmark.h>

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

namespace sonarslam::smooth
{
/// One observation used by the EKF (a row of associations.csv): the robot-frame measurement
/// of a landmark at one step, and its covariance. Points are (x, y) in the robot frame; lines
/// are (rho, alpha) in the robot frame with rho >= 0.
struct Association
{
  std::size_t step = 0;  ///< Index of the step (and of its pose in the trajectory).
  double time = 0;
  int landmarkId = 0;
  LandmarkType type = LandmarkType::Point;
  Eigen::Vector2d measurement = Eigen::Vector2d::Zero();
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Identity();
  bool initialised = false;  ///< The observation that created the landmark in the EKF.
};

/// Reads associations.csv (header `step,time,landmark_id,type,z0,z1,r00,r01,r11,initialised`).
/// Throws std::runtime_error naming the file, line and column for a missing file, a wrong
/// header, a malformed number, an unknown type, a negative line rho or a covariance that is
/// not symmetric positive definite.
std::vector<Association> readAssociationsCsv(const std::string& path);

/// Writes associations.csv in the same format, atomically (used by tests and the oracle dump).
void writeAssociationsCsv(const std::string& path, const std::vector<Association>& associations);

}  // namespace sonarslam::smooth
