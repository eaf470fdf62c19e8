#pragma once
/// What a SLAM run produces: the estimated trajectory with its covariance, the map, and the
/// associations and innovations of every update (the contents of the run's output files).

#include <sonarslam/core/pose.h>
#include <sonarslam/slam/landmark_type.h>
#include <sonarslam/slam/line_extent.h>

#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <stdexcept>
#include <vector>

namespace sonarslam::slam
{
/// A map landmark in the world frame (a map.json entry).
struct LandmarkRecord
{
  int id = 0;
  LandmarkType type = LandmarkType::Point;
  Eigen::Vector2d params = Eigen::Vector2d::Zero();  ///< (x, y) or (rho, alpha).
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();
  std::optional<Segment> extent;  ///< Lines only.
  int observations = 0;           ///< Sightings that updated or created it in the filter.
};

/// One observation that updated or initialised a landmark (an associations.csv row).
struct AssociationRecord
{
  std::size_t step = 0;
  double time = 0;
  int landmarkId = 0;
  LandmarkType type = LandmarkType::Point;
  Eigen::Vector2d z = Eigen::Vector2d::Zero();  ///< Robot frame.
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();
  bool initialised = false;
};

/// The innovation of one update with its 2-sigma bounds (an innovations.csv row).
struct InnovationRecord
{
  std::size_t step = 0;
  double time = 0;
  int landmarkId = 0;
  LandmarkType type = LandmarkType::Point;
  Eigen::Vector2d innovation = Eigen::Vector2d::Zero();
  Eigen::Vector2d bound2Sigma = Eigen::Vector2d::Zero();  ///< 2 sqrt(S_kk).
};

/// The filter's robot pose after one step.
struct PoseRecord
{
  std::size_t step = 0;
  double time = 0;
  Pose2 pose;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
};

/// What one step of the filter did.
struct StepReport
{
  std::vector<AssociationRecord> associations;
  std::vector<InnovationRecord> innovations;
  std::size_t pointsOffered = 0, linesOffered = 0;       ///< Features given to the filter.
  std::size_t pointsPaired = 0, linesPaired = 0;         ///< Jointly compatible with the map.
  std::size_t pointUpdates = 0, lineUpdates = 0;         ///< Used to update.
  std::size_t pointsInitialised = 0, linesInitialised = 0;
};

/// Thrown when the filter's state stops being a valid Gaussian: a non-finite mean or a
/// covariance that is not symmetric positive definite. The message names the step.
struct DivergenceError : std::runtime_error
{
  using std::runtime_error::runtime_error;
};

}  // namespace sonarslam::slam
