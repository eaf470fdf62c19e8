#pragma once
/// One firing of the whole sonar ring, and one step of a run.

#include <sonarslam/core/pose.h>
#include <sonarslam/core/sonar_ring.h>

#include <memory>
#include <optional>
#include <vector>

namespace sonarslam
{
/// The ranges of one ring firing, indexed like the ring's sensors. A sensor with no echo has
/// no value (MRPT stores 0 for it).
struct SonarScan
{
  std::shared_ptr<const SonarRing> ring;
  std::vector<std::optional<double>> ranges;
  /// By ring index: whether the observation listed the sensor. Empty (the usual case): it
  /// listed the whole ring, each value the sensor's latest, new or a repeat. A driver that
  /// publishes each ping on its own (a ROS sensor_msgs/Range per ping, a rawlog converted from
  /// it) lists a subset: a listed sensor's value is a new ping, an unlisted one's range holds
  /// its previous value and is no reading of this step (ReadingTimeline marks it not fresh).
  std::vector<bool> listed{};

  bool hasEcho(std::size_t index) const { return ranges.at(index).has_value(); }
  /// Whether the observation listed sensor `index` (always, for a whole-ring observation).
  bool isListed(std::size_t index) const { return listed.empty() || listed.at(index); }
  std::size_t echoCount() const;
};

/// One step of a run: the odometry pose when the ring fired, the scan, and the true pose when
/// the log carries ground truth.
struct Step
{
  std::size_t index = 0;
  double time = 0;  ///< Seconds since the epoch (MRPT timestamps converted).
  Pose2 odometry;
  SonarScan scan;
  std::optional<Pose2> truth;
};

}  // namespace sonarslam
