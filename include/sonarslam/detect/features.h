#pragma once
/// The features the detectors hand to SLAM: points (corners, edges, poles) and lines (walls).

#include <sonarslam/core/pose.h>

#include <Eigen/Core>
#include <cstddef>
#include <vector>

namespace sonarslam::detect
{
/// A point reflector found by triangulation-based fusion, in the robot frame of the step that
/// detected it (the robot's odometry pose at that step).
struct PointFeature
{
  Point2 position;                                       ///< Robot frame.
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();  ///< Of `position`, robot frame.
  std::size_t supportingIntersections = 0;
  std::size_t sensorIndex = 0;  ///< Ring index of the current reading that found it.
};

/// How a line feature was found.
enum class LineOrigin
{
  Triplet,  ///< Three adjacent sonars of one scan (the paper's section III).
  Motion    ///< One sonar's consecutive readings while the robot moved (MotionLineDetector).
};

/// A wall seen by three adjacent sonars, or by one sonar in motion, in the robot frame: the points p with
/// p.x cos(alpha) + p.y sin(alpha) = rho, rho >= 0, and the segment the middle beam covers.
struct LineFeature
{
  double rho = 0;
  double alpha = 0;
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();  ///< Of (rho, alpha).
  Point2 endpointA, endpointB;                           ///< Robot frame, on the line.
  /// The triplet's sensors (ring indices); for a motion line all three name its one sonar.
  std::size_t clockwiseSensor = 0, middleSensor = 0, counterClockwiseSensor = 0;
  LineOrigin origin = LineOrigin::Triplet;
  std::size_t readings = 3;  ///< Readings the line was fitted to.
};

/// One fresh sonar reading with an echo, as the EKF uses it to update the point landmarks it
/// hits ([slam] point_updates = readings), placed in the robot frame of its step.
struct RangeReading
{
  std::size_t sensor = 0;  ///< Ring index.
  double range = 0;        ///< Metres.
  double rangeStd = 0;     ///< Its standard deviation ([line_detector] range_std_m, _fraction).
  /// The transducer's pose when it fired, in the frame of the step's odometry pose: a ring
  /// fires over a cycle, and the robot's motion since the firing is in this pose.
  Pose2 transducer;
  double aperture = 0;                ///< Full cone angle of the beam.
  /// How far off its axis the transducer hears a specular wall ([line_detector] wall_lobe_deg):
  /// a wall whose normal through it lies this close to the axis returns the perpendicular range.
  double wallLobe = 0;
  double minRange = 0, maxRange = 0;  ///< The ring's limits; a range at maxRange is no echo.
};

/// Everything the detectors found in one step.
struct StepFeatures
{
  std::size_t step = 0;
  double time = 0;
  Pose2 odometry;
  std::vector<PointFeature> points;
  std::vector<LineFeature> lines;
  std::vector<RangeReading> readings;  ///< The step's fresh echoes, in ring order.
  std::size_t freshReadings = 0;     ///< New pings in this step's ring (echo or not).
  std::size_t repeatedReadings = 0;  ///< Values the driver repeated from earlier pings.
  /// Of the sensors whose published value is an echo, the share that echoed anew in this
  /// step (1 on a ring that fires at once and always echoes anew; 1 when none echoes): how
  /// much of a full ring's look the step is (the [slam] tentative list's auto age counts it).
  double freshEchoShare = 1.0;
  /// Slots of the TBF window in effect after this step (window_size, or what auto made it).
  std::size_t windowSlots = 0;
};

}  // namespace sonarslam::detect
