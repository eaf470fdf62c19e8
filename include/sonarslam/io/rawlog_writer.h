#pragma once
/// Writing a run as an MRPT rawlog (gzip-compressed), in either of MRPT's two formats.

#include <sonarslam/core/sonar_scan.h>

#include <optional>
#include <string>
#include <vector>

namespace sonarslam::io
{
/// MRPT's two rawlog layouts.
enum class RawlogFormat
{
  /// Plain observation sequence: CObservationOdometry (absolute odometry pose),
  /// CObservationRange, CObservationRobotPose ("GROUND_TRUTH") per step.
  Observations,
  /// Action/sensory-frame pairs: CActionRobotMovement2D (odometry increment) followed by a
  /// CSensoryFrame holding the CObservationRange and the ground-truth CObservationRobotPose.
  ActionSensoryFrame
};

/// What to write besides the steps.
struct RawlogWriteOptions
{
  RawlogFormat format = RawlogFormat::Observations;
  std::string sonarLabel = "SONAR";
  std::string groundTruthLabel = "GROUND_TRUTH";
  /// Embedded as a CObservationComment at the start of the log (the simulator's scenario).
  std::optional<std::string> scenarioText;
  int compressionLevel = 9;
  /// Range written for a reading without echo: 0 (MRPT's convention) or the maximum range
  /// (what much hardware reports). The reader takes both as no echo.
  double noEchoValue = 0.0;
};

/// Writes the steps to `path` (atomically: a temporary file renamed on success). Steps must
/// share one ring geometry. Throws std::runtime_error naming the file on failure.
void writeRun(const std::string& path, const std::vector<Step>& steps,
              const RawlogWriteOptions& options = {});

/// Parses "observations" / "sf" (action/sensory-frame) for command-line options.
RawlogFormat parseRawlogFormat(const std::string& name);

}  // namespace sonarslam::io
