#pragma once
/// The true motion of the simulated robot: a differential drive that follows waypoints at a
/// set speed and turns in place towards each next waypoint.

#include <sonarslam/core/pose.h>

#include <mrpt/config/CLoadableOptions.h>

#include <optional>
#include <string>
#include <vector>

namespace sonarslam::sim
{
/// The `[path]` section of a scenario.
struct PathOptions : public mrpt::config::CLoadableOptions
{
  Pose2 start;                   ///< Key `start = x y heading_deg`.
  std::vector<Point2> waypoints; ///< Key `waypoints = x y, x y, ...` (at least one).
  int laps = 1;                  ///< How many times the waypoint list is driven.
  double speed = 0.15;           ///< Forward speed on straight legs [m/s].
  double turnRateDeg = 20.0;     ///< Speed of the in-place turns [deg/s].
  /// Key `final_heading_deg`: when set, the robot turns in place to it after the last waypoint
  /// (to end at its start pose, say).
  std::optional<double> finalHeading;

  /// Throws sonarslam::ConfigError naming the key for malformed or missing values.
  void loadFromConfigFile(const mrpt::config::CConfigFileBase& source,
                          const std::string& section) override;
  void saveToConfigFile(mrpt::config::CConfigFileBase& target,
                        const std::string& section) const override;
};

/// How far the robot has moved by some time: distance driven forward and signed rotation
/// turned (both accumulated from the start, so differences give the wheel motion in between).
struct Progress
{
  double distance = 0;
  double rotation = 0;
};

/// The robot's true trajectory as a sequence of in-place turns and straight legs.
class WaypointPath
{
 public:
  /// Throws std::invalid_argument when two consecutive waypoints coincide with the robot's
  /// position (a leg of zero length has no direction).
  explicit WaypointPath(const PathOptions& options);

  double duration() const;  ///< Seconds until the last waypoint is reached.
  /// The pose at time t (seconds from the start); before 0 the start, after the end the end.
  Pose2 poseAt(double t) const;
  Progress progressAt(double t) const;
  double length() const;  ///< Total distance driven forward [m].

 private:
  struct Segment  ///< One turn in place (distance 0) or one straight leg (rotation 0).
  {
    double startTime, duration;
    Pose2 startPose;
    double distance, rotation;
    Progress before;
  };
  const Segment* segmentAt(double t) const;

  std::vector<Segment> segments_;
  Pose2 start_;
};

}  // namespace sonarslam::sim
