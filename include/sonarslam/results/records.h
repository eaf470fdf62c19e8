#pragma once
/// What an EKF-SLAM run produces besides its map, one record per row of its output files:
/// the robot pose with its covariance per step, the associations and the innovations of every
/// update. The same types flow from the filter to the smoother, the report and the files.

#include <sonarslam/core/pose.h>
#include <sonarslam/results/landmark.h>

#include <Eigen/Core>
#include <cstddef>
#include <stdexcept>

namespace sonarslam::results
{
/// A result file that exists but cannot be used: the message names the file, the entry (line,
/// column or landmark) and the problem.
struct FormatError : std::runtime_error
{
  using std::runtime_error::runtime_error;
};

/// A pose at a time (seconds): a line of a TUM trajectory.
struct StampedPose
{
  double time = 0;
  Pose2 pose;
};

/// The filter's robot pose after one step, with its covariance over (x, y, theta).
struct PoseEstimate
{
  std::size_t step = 0;
  double time = 0;
  Pose2 pose;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
};

/// The robot pose covariance of one step (an ekf_covariance.csv row).
struct PoseCovariance
{
  std::size_t step = 0;
  double time = 0;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
};

/// One observation that updated or initialised a landmark (an associations.csv row): the
/// robot-frame measurement (points (x, y); lines (rho, alpha) with rho >= 0) and its covariance.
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

/// One raw sonar reading that updated a landmark in the EKF (a readings.csv row; [slam]
/// point_updates or line_updates = readings): what the filter's scalar update used, so that the
/// smoother can use the same measurement. A reading of geometric range d reads d (1 + k), k the
/// run's range scale error; the geometric range is models::observeWallRange (a wall) or
/// models::observeRange (a point landmark, a cylinder of the landmark's radius) from the
/// transducer at `transducer` of the step's robot pose.
struct ReadingUpdate
{
  std::size_t step = 0;  ///< Index of the step (and of its pose in the trajectory).
  double time = 0;
  int landmarkId = 0;
  LandmarkType type = LandmarkType::Line;
  /// The transducer's pose when it fired, in the frame of the step's robot pose (the ring
  /// fires over a cycle: the robot's motion since the firing is in it). The range models use
  /// its position; the yaw is the beam's axis.
  Pose2 transducer;
  double range = 0;  ///< Metres, as measured (d (1 + k) plus noise).
  /// Standard deviation (m) of the range in the update: the square root of the variance the
  /// filter used (the reading's own and [slam] point_range_std_m or wall_range_std_m).
  double sigma = 0;
};

/// Two EKF landmarks found to be one (a merges.csv row): from step `step` on, landmark
/// `absorbedId` is `intoId`; its earlier associations are observations of `intoId`.
struct LandmarkMerge
{
  std::size_t step = 0;
  double time = 0;
  int absorbedId = 0;
  int intoId = 0;
};

/// The innovation of one update with its 2-sigma bounds 2 sqrt(S_kk) (an innovations.csv row).
/// A range reading of a point landmark measures one component: nu0 and bound0 only.
struct Innovation
{
  std::size_t step = 0;
  double time = 0;
  int landmarkId = 0;
  LandmarkType type = LandmarkType::Point;
  Eigen::Vector2d innovation = Eigen::Vector2d::Zero();
  Eigen::Vector2d bound2Sigma = Eigen::Vector2d::Zero();
  /// Measured components, 2 or 1 (a range reading: the second is 0 and means nothing).
  int components = 2;
  /// The bounds of this measurement alone: without the inflation that counts a landmark's
  /// correlated measurements within a stretch of travel as one ([slam]
  /// point_correlation_travel_m, line_correlation_travel_m, point_reading_correlation_travel_m)
  /// and without Huber's weight. The count divides the information among the measurements
  /// and so widens bound2Sigma until nearly every innovation lies inside it; each
  /// measurement's own error is unchanged by it, so for a consistent filter about 95 % of the
  /// innovations still lie inside these. Equal to bound2Sigma where nothing was inflated.
  Eigen::Vector2d bound2SigmaAlone = Eigen::Vector2d::Zero();
};

}  // namespace sonarslam::results
