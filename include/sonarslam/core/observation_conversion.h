#pragma once
/// Conversion between MRPT's CObservationRange and sonarslam's ring and scan types.

#include <sonarslam/core/sonar_scan.h>

#include <memory>
#include <string>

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
void scanToObservation(const SonarScan& scan, mrpt::obs::CObservationRange& obs,
                       double noEchoValue = 0.0);

}  // namespace sonarslam
