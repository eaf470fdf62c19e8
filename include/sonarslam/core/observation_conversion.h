#pragma once
/// Conversion between MRPT's CObservationRange and sonarslam's ring and scan types.

#include <sonarslam/core/sonar_scan.h>

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace mrpt::obs
{
class CObservationRange;
}

namespace sonarslam
{
/// The ring geometry an observation describes. Throws std::invalid_argument when the sensor
/// poses are missing (all sensors at one pose) or the beam parameters are not usable.
std::shared_ptr<const SonarRing> ringFromObservation(const mrpt::obs::CObservationRange& obs,
                                                     double maxAdjacentGapRad =
                                                         SonarRing::kDefaultMaxAdjacentGap);

/// The scan an observation holds, on `ring` (which must be this observation's ring). Throws
/// std::invalid_argument naming the sensor for NaN, infinite or negative ranges and for a
/// sensor id the ring does not know. Ranges of 0 (MRPT's "no echo") and ranges at or beyond
/// the ring's maximum are no-echo readings.
SonarScan scanFromObservation(const mrpt::obs::CObservationRange& obs,
                              std::shared_ptr<const SonarRing> ring);

/// Fills `obs` with the ring geometry and the ranges of `scan`, writing `noEchoValue` for a
/// reading without echo (MRPT's convention is 0; much hardware reports its maximum range).
/// A scan that lists part of the ring (SonarScan::listed) gives an observation of only the
/// listed sensors, possibly none.
void scanToObservation(const SonarScan& scan, mrpt::obs::CObservationRange& obs,
                       double noEchoValue = 0.0);

/// The scans of a stream of range observations, in order, where an observation may list only
/// part of its ring: a driver that publishes each ping on its own (a ROS sensor_msgs/Range per
/// ping, and rawlogs converted from such bags) gives observations of one or a few sensors.
///
/// The first observation of a sensor label lists its whole ring and fixes the ring's sensor
/// ids. A later observation of that label then
/// - lists every one of those ids: a whole-ring observation (with other poses or beam
///   parameters than before it is a ring of new geometry, as scanFromObservation reads it);
/// - lists some of them (or none): a partial scan of the known ring. Each listed sensor must
///   have the ring's pose and the observation the ring's beam parameters. Its listed sensors
///   hold their new ping; the unlisted ones keep their previous value and are marked unlisted
///   (SonarScan::listed), so that the readings see no fresh reading of them (neither an echo
///   nor "no echo") while everything that looks at the ring's latest values sees the same
///   values as from a driver that republishes the whole ring;
/// - names an id the ring does not have: an error. This is also how a label whose first
///   observation listed only part of the ring is refused (its ring is not known: the whole
///   ring's geometry cannot be guessed from its parts, nor taken from a configuration that
///   does not describe it).
class ObservationScans
{
 public:
  explicit ObservationScans(double maxAdjacentGapRad = SonarRing::kDefaultMaxAdjacentGap);

  /// The scan of the next observation. Throws std::invalid_argument saying what is wrong
  /// (see the class comment, and scanFromObservation for the ranges), and then changes
  /// nothing: the stream may go on as if the observation had not come.
  SonarScan scan(const mrpt::obs::CObservationRange& obs);

  /// The two halves of scan(), for a caller that must not take an observation in before
  /// something else accepted it (the facade: its detectors may still refuse the step). check
  /// gives the scan scan() would give and changes nothing, whether it throws or not;
  /// commit(obs.sensorLabel, that scan) then takes it in (the ring and the latest values the
  /// label's next observations are read on). A scan not committed leaves the stream as if
  /// its observation had not come.
  SonarScan check(const mrpt::obs::CObservationRange& obs) const;
  void commit(const std::string& sensorLabel, const SonarScan& scan);

 private:
  struct KnownRing
  {
    std::shared_ptr<const SonarRing> ring;
    std::vector<std::optional<double>> values;  ///< By ring index: the latest value.
  };
  std::map<std::string, KnownRing> known_;  ///< By sensor label.
  double maxAdjacentGap_;
};

}  // namespace sonarslam
