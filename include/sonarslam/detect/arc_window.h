#pragma once
/// The sliding window of past sonar arcs that TBF intersects new readings with.

#include <sonarslam/core/pose.h>
#include <sonarslam/core/sonar_arc.h>

#include <cstddef>
#include <deque>
#include <optional>
#include <vector>

namespace sonarslam::detect
{
/// When the window takes a new scan (paper section II-B.2).
enum class WindowUpdateRule
{
  /// Original TBF (equation 2): a scan enters when some transducer has moved more than d_t
  /// since the newest entry; otherwise the scan is not stored. Turning in place moves the
  /// transducers, so the window fills with scans taken from one robot position.
  SensorDisplacement,
  /// The paper's update (equation 3): a scan enters when the robot has moved more than d'_t
  /// since the newest entry was first stored; otherwise it replaces the newest entry. Turning
  /// in place thus keeps the older entries, taken from other positions, in the window.
  RobotDisplacement
};

/// The arcs of one scan in the odometry frame, as the window stores them.
struct WindowEntry
{
  std::size_t step = 0;
  Pose2 robotPose;                             ///< Odometry pose when the scan was taken.
  std::vector<Point2> sensorPositions;         ///< Every transducer, by ring index.
  std::vector<std::optional<SonarArc>> arcs;   ///< By ring index; none = no usable reading.
};

/// A bounded window of past scans with one of the two update rules.
class SlidingArcWindow
{
 public:
  /// What update() did with the scan it was given.
  enum class Update
  {
    Appended,        ///< Stored as a new entry (the oldest dropped when the window was full).
    ReplacedNewest,  ///< Took the place of the newest entry (robot-displacement rule only).
    Discarded        ///< Not stored (sensor-displacement rule only).
  };

  /// `minDisplacement` is d_t or d'_t (metres) depending on `rule`; capacity >= 1.
  SlidingArcWindow(std::size_t capacity, WindowUpdateRule rule, double minDisplacement);

  /// Applies the update rule to a new scan.
  Update update(WindowEntry entry);

  const std::deque<WindowEntry>& entries() const { return entries_; }
  std::size_t capacity() const { return capacity_; }
  void clear();

 private:
  bool movedEnough(const WindowEntry& entry) const;

  std::size_t capacity_;
  WindowUpdateRule rule_;
  double minDisplacement_;
  std::deque<WindowEntry> entries_;
  /// Robot position when the newest entry was first stored: replacing the entry keeps it,
  /// so slow driving still adds an entry every d'_t metres.
  Point2 newestAnchor_;
};

}  // namespace sonarslam::detect
