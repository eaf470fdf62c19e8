#pragma once
/// The offline optimum: a batch least-squares smoother over every pose and landmark of a run.

#include <sonarslam/core/pose.h>
#include <sonarslam/results/records.h>
#include <sonarslam/results/slam_csv.h>
#include <sonarslam/results/landmark.h>
#include <sonarslam/smooth/line_geometry.h>
#include <sonarslam/smooth/smoother_options.h>
#include <sonarslam/slam/odometry_noise.h>

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

namespace sonarslam::smooth
{
/// Everything the smoother needs: the odometry and the initial pose of every step, the initial
/// landmarks, and the observations with their associations.
struct SmootherInput
{
  std::vector<Pose2> odometry;      ///< Odometry pose of each step (increments become factors).
  std::vector<Pose2> initialPoses;  ///< Initial estimate of each step's pose (the EKF's).
  std::vector<results::Landmark> landmarks;  ///< Initial landmark estimates (the EKF's map).
  std::vector<results::Association> associations;  ///< Association::step indexes the two vectors above.
  /// The EKF's odometry noise model (the slam stage's `[odometry_noise]`), so that both
  /// estimators weigh the odometry alike.
  slam::OdometryNoiseModel odometryNoise;
};

/// How the solve went, in Ceres's terms (cost = half the sum of squared whitened residuals).
struct SolveSummary
{
  double initialCost = 0;
  double finalCost = 0;
  int iterations = 0;
  double seconds = 0;  ///< Wall time of building, solving and recovering covariances.
  double covarianceSeconds = 0;  ///< The part of `seconds` spent recovering covariances.
  bool converged = false;
  std::string report;  ///< Ceres's one-line summary.
};

/// The smoothed trajectory and map.
struct SmootherResult
{
  std::vector<Pose2> poses;         ///< One per step.
  std::vector<results::Landmark> landmarks;  ///< Same order and ids as the input; params normalised,
                                    ///< covariance recovered, line extents projected anew.
  SolveSummary summary;
  /// Covariance of the final pose (x, y, theta) relative to the first one (the fixed gauge).
  std::optional<Eigen::Matrix3d> finalPoseCovariance;
  std::size_t odometryFactors = 0, pointFactors = 0, lineFactors = 0;
  std::size_t unobservedLandmarks = 0;  ///< Landmarks without observations, left unchanged.
};

/// Builds and solves the problem: odometry factors between consecutive poses, a point or line
/// factor per association, all whitened by the square root of their information; poses and
/// lines have their angles on a wrapping manifold; the first pose is held fixed (the gauge).
/// Throws std::invalid_argument for inconsistent input (sizes, unknown landmark ids, type
/// mismatches, step indices out of range, covariances not positive definite).
SmootherResult smoothRun(const SmootherInput& input, const SmootherOptions& options);

}  // namespace sonarslam::smooth
