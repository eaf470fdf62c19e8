#pragma once
/// Scoring point and line detections against the simulator's ground truth (issue 3).
///
/// Every detection is placed in the world with the TRUE robot pose of its step (so odometry
/// drift does not count against the detector), then:
///
///  - point: correct when within `point_gate` (0.15 m) of a true point reflector (concave
///    corner vertex, convex edge point, or the surface of a pole facing the detection: a sonar
///    hears a column from its surface). precision = correct / detections;
///    rmse_m = RMS distance of the correct detections to their nearest reflector.
///  - recall: of the true point reflectors that were "seen" (in some step the true robot
///    position came within `recall_range` of it, and within the ring's maximum range, with a
///    clear line of sight), the fraction with at least one correct detection nearest to it.
///  - on_wall_fraction: of all point detections, the fraction that is not correct (farther
///    than `point_gate` from every true point reflector) and lies within `wall_gate` of a wall
///    face (any reflecting segment: room walls and furniture faces). These are the paper's
///    "false point features on the wall".
///  - line: the segment between its endpoints, placed in the world; correct when some wall face
///    that the true robot position is in front of has a direction within `line_angle_gate`
///    (5 degrees) of the line's, and the line's midpoint lies within `line_offset_gate`
///    (0.10 m) of the face's line and projects onto the face (between its ends).
///    angle_rmse_deg and offset_rmse_m: RMS angle difference and midpoint-to-face distance of
///    the correct lines; offset_mean_m: their mean signed midpoint offset (positive = in front
///    of the face, towards the robot: the centreline model's bias); endpoint_error_m: mean
///    distance of each endpoint of a correct line to where the same beam-edge ray (from the
///    middle sensor, under the true pose) meets the true face's line.
///  - nees_mean (points and lines): the mean normalised estimation error squared of the correct
///    detections, e^T P^-1 e with e the error against the true reflector (world frame) or the
///    true face's (rho, alpha) in the true robot frame, and P the detector's covariance. A
///    consistent 2-dof covariance gives 2; more means the covariance is too small.

#include <sonarslam/core/sonar_scan.h>
#include <sonarslam/detect/features.h>

#include <mrpt/config/CLoadableOptions.h>

#include <cstddef>
#include <string>
#include <vector>

namespace sonarslam::sim
{
class World;
}

namespace sonarslam::eval
{
/// The gates of the scoring, INI section [detection_scoring]; defaults equal
/// config/default.ini (the values).
struct DetectionScoringOptions : public mrpt::config::CLoadableOptions
{
  double pointGate = 0.15;      ///< point_gate_m
  double lineAngleGate = 0.08726646259971647;  ///< line_angle_gate_deg (5 degrees)
  double lineOffsetGate = 0.10;  ///< line_offset_gate_m
  double wallGate = 0.15;        ///< wall_gate_m
  /// recall_range_m: how close the robot must come for a reflector to count as seen. 3 m is
  /// the simulated on-axis reach of a 5 cm pole and above that of a convex edge (2.5 m).
  double recallRange = 3.0;

  void loadFromConfigFile(const mrpt::config::CConfigFileBase& config,
                          const std::string& section) override;
  void saveToConfigFile(mrpt::config::CConfigFileBase& config,
                        const std::string& section) const override;
};

/// Point-detector figures. Ratios are NaN when their denominator is zero.
struct PointDetectionScore
{
  std::size_t steps = 0, stepsWithFeature = 0, count = 0, correct = 0, onWall = 0;
  std::size_t reflectorsSeen = 0, reflectorsDetected = 0;
  double precision = 0, recall = 0, rmse = 0, onWallFraction = 0;
  double neesMean = 0;
};

/// One correct line detection against its true face: what tools/line_errors.py reads
/// (`sonarslam detect` writes them as line_errors.csv) to measure how the errors of one face's
/// consecutive features correlate with the travel between them, and the NEES by origin.
struct LineErrorRecord
{
  std::size_t step = 0;
  std::size_t face = 0;     ///< Index into World::walls() of the matched face.
  std::string faceName;     ///< Its name (a closed room wall names all its faces alike).
  detect::LineOrigin origin = detect::LineOrigin::Triplet;
  std::size_t readings = 0;
  double travel = 0;        ///< The true path length from the first step to this one [m].
  Eigen::Vector2d error = Eigen::Vector2d::Zero();  ///< (rho, alpha) minus the true face's.
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();  ///< The detector's.
};

/// Line-detector figures. Ratios and errors are NaN when nothing was there to measure.
struct LineDetectionScore
{
  std::size_t stepsWithFeature = 0, count = 0, correct = 0;
  double precision = 0, angleRmseDeg = 0, offsetRmse = 0, offsetMean = 0, endpointError = 0;
  double neesMean = 0;
  std::vector<LineErrorRecord> errors;  ///< Every correct line, in step order.
};

/// The figures of both detectors on one run.
struct DetectionScore
{
  PointDetectionScore point;
  LineDetectionScore line;
};

/// Scores `features` (one entry per step, as detect::detectRun gives them) against the world
/// using each step's true pose. `steps` must hold every step the features name, with truth;
/// throws std::invalid_argument naming the step otherwise.
DetectionScore scoreDetections(const std::vector<detect::StepFeatures>& features,
                               const std::vector<Step>& steps, const sim::World& world,
                               const DetectionScoringOptions& options = {});

}  // namespace sonarslam::eval
