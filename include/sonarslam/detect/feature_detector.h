#pragma once
/// Both detectors over a run: the stage's entry point for the CLI and for SLAM.

#include <sonarslam/core/ring_timing.h>
#include <sonarslam/core/sonar_readings.h>
#include <sonarslam/core/sonar_scan.h>
#include <sonarslam/detect/features.h>
#include <sonarslam/detect/line_detector.h>
#include <sonarslam/detect/motion_line_detector.h>
#include <sonarslam/detect/tbf_options.h>
#include <sonarslam/detect/tbf_point_detector.h>

#include <vector>

namespace mrpt::config
{
class CConfigFileBase;
}

namespace sonarslam::detect
{
/// The options of every detector and of what feeds them: sections [ring_timing], [input],
/// [tbf], [wall_rejection], [line_detector] and [motion_lines].
struct DetectorOptions
{
  RingTimingOptions ringTiming;
  InputOptions input;
  TbfOptions tbf;
  WallRejectionOptions wallRejection;
  LineDetectorOptions line;
  MotionLineOptions motionLines;

  /// Reads the sections (absent ones keep their defaults); throws ConfigError.
  static DetectorOptions fromConfig(const mrpt::config::CConfigFileBase& config);
  /// Writes the sections with every effective value.
  void saveTo(mrpt::config::CConfigFileBase& config) const;
};

/// Of the sensors whose published value is an echo (fresh or a repeat), the share whose value
/// is a new ping; 1 when no sensor echoes (StepFeatures::freshEchoShare).
double freshEchoShare(const StepReadings& readings);

/// Turns each step into fresh, timed readings (ReadingTimeline) and runs the TBF point
/// detector and the line detector on them.
class FeatureDetector
{
 public:
  explicit FeatureDetector(const DetectorOptions& options);

  /// The features of the next step (steps must come in time order).
  StepFeatures process(const Step& step);
  void reset()
  {
    points_.reset();
    timeline_.reset();
    motionLines_.reset();
  }

  const ReadingTimeline& timeline() const { return timeline_; }

 private:
  ReadingTimeline timeline_;
  TbfPointDetector points_;
  LineDetector lines_;
  MotionLineDetector motionLines_;
  /// A reading's standard deviation, rangeSigma(rangeStd_, rangeStdFraction_, range) ([line_detector]).
  double rangeStd_, rangeStdFraction_;
  double wallLobe_;  ///< [line_detector] wall_lobe_deg.
};

/// The features of every step of a run, from a fresh detector.
std::vector<StepFeatures> detectRun(const std::vector<Step>& steps,
                                    const DetectorOptions& options);

}  // namespace sonarslam::detect
