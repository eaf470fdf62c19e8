#pragma once
/// Importing sonar logs kept as plain text (one file of ranges, one of poses) into a run.

#include <sonarslam/core/sonar_scan.h>

#include <string>
#include <vector>

namespace mrpt::config
{
class CConfigFileBase;
}

namespace sonarslam::io
{
/// How to read a text log: units, the no-echo value and the ring geometry, none of which the
/// text files themselves say. INI section [text_log]:
///
///     time_unit_s       = 0.001          ; timestamps in ms
///     range_unit_m      = 0.001          ; ranges in mm
///     position_unit_m   = 0.001          ; pose x, y in mm
///     angle_unit_deg    = 0.1            ; pose theta in tenths of a degree
///     no_echo_value     = 5110           ; readings >= this (in file units) mean no echo
///     sensor_headings_deg = -90 -37.5 -22.5 -7.5 7.5 22.5 37.5 90   ; one per range column
///     sensor_x_m        = 0 ...          ; mounting offsets, one per column (default 0)
///     sensor_y_m        = 0 ...
///     aperture_deg      = 22.5
///     min_range_m       = 0.15
///     max_range_m       = 5.11
struct TextLogFormat
{
  double timeUnit = 0.001, rangeUnit = 0.001, positionUnit = 0.001, angleUnitDeg = 0.1;
  double noEchoValue = 5110;
  std::vector<double> sensorHeadingsDeg;
  std::vector<double> sensorX, sensorY;
  double apertureDeg = 22.5, minRange = 0.15, maxRange = 5.11;

  /// Reads [text_log]; throws ConfigError for unknown keys, bad values or geometry lists whose
  /// lengths disagree.
  void loadFromConfigFile(const mrpt::config::CConfigFileBase& config,
                          const std::string& section = "text_log");
};

/// Reads `rangesPath` (`timestamp r1 .. rN` per line) and `posesPath` (`timestamp x y theta`),
/// pairing each range row with the latest pose at or before its timestamp. Throws
/// std::runtime_error naming the file and line for malformed rows, column counts that do not
/// match the sensor geometry, negative or NaN values, or a range row before any pose.
std::vector<Step> importTextLog(const std::string& rangesPath, const std::string& posesPath,
                                const TextLogFormat& format);

}  // namespace sonarslam::io
