#pragma once
/// Both detectors over a run: the stage's entry point for the CLI and for SLAM.

#include <sonarslam/core/sonar_scan.h>
#include <sonarslam/detect/features.h>
#include <sonarslam/detect/line_detector.h>
#include <sonarslam/detect/tbf_options.h>
#include <sonarslam/detect/tbf_point_detector.h>

#include <vector>

namespace mrpt::config
{
class CConfigFileBase;
}

namespace sonarslam::detect
{
/// The options of every detector: sections [tbf], [wall_rejection] and [line_detector].
struct DetectorOptions
{
  TbfOptions tbf;
  WallRejectionOptions wallRejection;
  LineDetectorOptions line;

  /// Reads the three sections (absent ones keep their defaults); throws ConfigError.
  static DetectorOptions fromConfig(const mrpt::config::CConfigFileBase& config);
  /// Writes the three sections with every effective value.
  void saveTo(mrpt::config::CConfigFileBase& config) const;
};

/// Runs the TBF point detector and the line detector on each step in turn.
class FeatureDetector
{
 public:
  explicit FeatureDetector(const DetectorOptions& options);

  /// The features of the next step (steps must come in time order).
  StepFeatures process(const Step& step);
  void reset() { points_.reset(); }

 private:
  TbfPointDetector points_;
  LineDetector lines_;
};

/// The features of every step of a run, from a fresh detector.
std::vector<StepFeatures> detectRun(const std::vector<Step>& steps,
                                    const DetectorOptions& options);

}  // namespace sonarslam::detect
