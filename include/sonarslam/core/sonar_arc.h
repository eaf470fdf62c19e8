#pragma once
/// The arc of possible reflector positions behind one sonar reading.

#include <sonarslam/core/pose.h>

namespace sonarslam
{
class SonarRing;

/// A sonar reading seen in the world frame: the reflector lies somewhere on the circle of
/// `radius` around the transducer, within `halfAperture` of the beam axis (Wijk and
/// Christensen's TBF arc, the paper's section II-A).
struct SonarArc
{
  Point2 centre;        ///< Transducer position in the world frame.
  double radius = 0;    ///< Measured range.
  double axis = 0;      ///< World-frame heading of the beam axis.
  double halfAperture = 0;

  /// True when the world-frame bearing `bearing` from the centre lies inside the arc's extent.
  bool containsBearing(double bearing, double tolerance = 0.0) const;

  /// The arc's point at world-frame bearing `bearing`.
  Point2 pointAt(double bearing) const;

  /// The arc's point on the beam axis (the centreline model's reflector estimate).
  Point2 axisPoint() const { return pointAt(axis); }
};

/// Builds the arc of sensor `sensorIndex` of `ring` reading `range` with the robot at `robotPose`.
SonarArc makeArc(const Pose2& robotPose, const SonarRing& ring, std::size_t sensorIndex,
                 double range);

}  // namespace sonarslam
