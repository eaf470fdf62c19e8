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

  bool hasEcho(std::size_t index) const { return ranges.at(index).has_value(); }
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
