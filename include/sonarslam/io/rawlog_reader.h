#pragma once
/// Reading a run from an MRPT rawlog, in either of MRPT's two rawlog formats.

#include <sonarslam/core/sonar_scan.h>

#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace sonarslam::io
{
/// A problem with a rawlog: the message names the file, the entry and what is wrong.
struct RawlogError : std::runtime_error
{
  using std::runtime_error::runtime_error;
};

/// How to read a rawlog.
struct RawlogReadOptions
{
  /// Sensor label of the sonar ring observations; empty takes every CObservationRange.
  std::string sonarLabel;
  /// Sensor label of the ground-truth CObservationRobotPose.
  std::string groundTruthLabel = "GROUND_TRUTH";
  /// Stop at the first unreadable entry and keep the steps before it instead of failing.
  bool allowTruncated = false;
};

/// What a rawlog held besides its steps (for `sonarslam info` and the evaluators).
struct RawlogSummary
{
  std::string path;
  std::string format;  ///< "action-sensoryframe" or "observations".
  std::size_t entries = 0;
  std::map<std::string, std::size_t> observationClasses;  ///< class name -> count
  std::map<std::string, std::size_t> sensorLabels;        ///< sensor label -> count
  bool truncated = false;        ///< Reading stopped early at a broken entry.
  std::string truncationReason;  ///< Why, when truncated.
  std::size_t sonarBeforeOdometry = 0;  ///< Sonar observations skipped: no odometry yet.
  /// Scenario text the simulator embedded (a CObservationComment), so a simulated log carries
  /// its own ground-truth world.
  std::optional<std::string> scenarioText;
};

/// A whole run: its steps in time order and what else the log held.
struct Run
{
  std::vector<Step> steps;
  RawlogSummary summary;
};

/// Reads every step of a rawlog. A step is one sonar ring observation, paired with the latest
/// odometry pose (CObservationOdometry, or the accumulated CActionRobotMovement2D increments)
/// and the latest ground-truth pose at or before it. An observation that lists only part of
/// its ring (a driver that publishes each ping on its own) is a step whose scan marks the
/// unlisted sensors (SonarScan::listed, read by ObservationScans in
/// core/observation_conversion.h): the first observation of each sensor label must list the
/// whole ring, and a later one naming a sensor id that ring does not have is an error naming
/// the entry. Throws RawlogError for a missing or
/// unreadable file, a truncated or corrupt entry (unless options.allowTruncated), a log without
/// sonar observations or without odometry, invalid ranges or missing sensor poses. Sonar
/// observations that come before the first odometry reading are skipped and counted.
Run readRun(const std::string& path, const RawlogReadOptions& options = {});

}  // namespace sonarslam::io
