#pragma once
/// What one step of the EKF-SLAM did; the records themselves are the result model's
/// (include/sonarslam/results/records.h).

#include <sonarslam/core/pose.h>
#include <sonarslam/results/landmark.h>
#include <sonarslam/results/records.h>
#include <sonarslam/slam/output_pose.h>

#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <stdexcept>
#include <vector>

namespace sonarslam::slam
{
/// What one step of the filter did.
struct StepReport
{
  std::vector<results::Association> associations;
  std::vector<results::Innovation> innovations;
  /// The raw readings that updated a landmark in this step (readings.csv), in update order.
  std::vector<results::ReadingUpdate> readings;
  /// Duplicate landmarks merged after this step's update (see merge_duplicates).
  std::vector<results::LandmarkMerge> merges;
  std::size_t pointsOffered = 0, linesOffered = 0;       ///< Features given to the filter.
  std::size_t pointsPaired = 0, linesPaired = 0;         ///< Jointly compatible with the map.
  std::size_t pointUpdates = 0, lineUpdates = 0;         ///< Used to update.
  std::size_t pointsInitialised = 0, linesInitialised = 0;
  /// Walls tied to the reference wall at a right angle in this step (right_angle_sigma_deg).
  std::size_t rightAngles = 0;
  /// Walls tied to the other face of their slab in this step (slab_max_thickness_m).
  std::size_t slabs = 0;
  /// Wall pieces of this step joined to another new wall of the step (join_new_wall_pieces).
  std::size_t newWallPiecesJoined = 0;
  /// The navigation output pose after this step (slam::OutputPose; SlamRun sets it).
  OutputPoseStep output;
};

/// Thrown when the filter's state stops being a valid Gaussian: a non-finite mean or a
/// covariance that is not symmetric positive definite. The message names the step.
struct DivergenceError : std::runtime_error
{
  using std::runtime_error::runtime_error;
};

}  // namespace sonarslam::slam
