#pragma once
/// The geometry of a ring of sonar transducers mounted on a robot.

#include <sonarslam/core/pose.h>

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace sonarslam
{
/// One transducer: its bus identifier and its pose on the robot (heading = pose.phi).
struct SonarSensor
{
  int id = 0;
  Pose2 onRobot;
};

/// A ring of sonars ordered counter-clockwise by heading, with the beam parameters shared by
/// the whole ring (as MRPT's CObservationRange stores them).
///
/// Adjacency comes from headings, not identifiers: the Pioneer ring numbers its sensors
/// clockwise and has two pairs that face the same way from opposite ends of the robot. Two
/// sensors are neighbours when they are consecutive in heading order and the heading gap
/// between them is at most `maxAdjacentGap`; so an 8-sonar front ring (-90..90 degrees) has
/// no neighbour across its open back. Equal headings are ordered by the bearing of the
/// mounting point from the robot centre, which is the order met when walking around the ring.
class SonarRing
{
 public:
  /// Throws std::invalid_argument on an empty ring, duplicate ids, non-positive aperture or an
  /// inconsistent range interval.
  SonarRing(std::vector<SonarSensor> sensors, double apertureRad, double minRange,
            double maxRange, double maxAdjacentGapRad = kDefaultMaxAdjacentGap);

  static constexpr double kDefaultMaxAdjacentGap = 0.7853981633974483;  // 45 degrees

  std::size_t size() const { return sensors_.size(); }
  const SonarSensor& sensor(std::size_t index) const { return sensors_.at(index); }
  const std::vector<SonarSensor>& sensors() const { return sensors_; }

  /// Ring index of the sensor with this bus id, if any.
  std::optional<std::size_t> indexOfId(int id) const;

  /// Counter-clockwise and clockwise neighbours, when the gap to them is small enough.
  std::optional<std::size_t> counterClockwiseNeighbour(std::size_t index) const;
  std::optional<std::size_t> clockwiseNeighbour(std::size_t index) const;

  /// Indices (cw, middle, ccw) of every sensor that has a neighbour on both sides.
  struct Triplet
  {
    std::size_t clockwise, middle, counterClockwise;
  };
  std::vector<Triplet> adjacentTriplets() const;

  double aperture() const { return aperture_; }   ///< Full cone angle of each beam.
  double minRange() const { return minRange_; }   ///< Shortest range the sensor reports.
  double maxRange() const { return maxRange_; }   ///< Longest range the sensor reports.
  double maxAdjacentGap() const { return maxAdjacentGap_; }

  /// True when both rings have the same sensors, poses and beam parameters.
  bool sameGeometryAs(const SonarRing& other, double tolerance = 1e-6) const;

  /// One line per sensor, for `sonarslam info`.
  std::string describe() const;

 private:
  std::vector<SonarSensor> sensors_;
  double aperture_, minRange_, maxRange_, maxAdjacentGap_;
};

}  // namespace sonarslam
