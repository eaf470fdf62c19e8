// Fuzz target: the INI/option reader. The bytes are an INI text (mrpt::config::CConfigFileMemory)
// read by every options loader of the program: detect::DetectorOptions::fromConfig ([ring_timing],
// [input], [tbf], [wall_rejection], [line_detector], [motion_lines]), [slam], [odometry_noise],
// [slam_mrpt_baseline], [smoother], [smoother_oracle], [detection_scoring] and [text_log].
// ConfigError is the documented error of all of them. Options the detectors accept are then
// used: a detect::FeatureDetector runs 12 synthetic steps of a 16-sonar ring with them
// (ConfigError and ReadingStreamError are its documented errors for options that do not fit
// the ring). An INI text that MRPT's own parser rejects ($env{...}, $eval{...}, @define
// syntax; std::exception from CConfigFileMemory) ends the input before any sonarslam reader.
// Any other exception, a crash or a sanitizer report is a finding.
#include "fuzz_support.h"

#include <mrpt/config/CConfigFileMemory.h>
#include <sonarslam/core/angle.h>
#include <sonarslam/core/option_reader.h>
#include <sonarslam/core/sonar_readings.h>
#include <sonarslam/detect/feature_detector.h>
#include <sonarslam/eval/detection_scoring.h>
#include <sonarslam/io/text_log_import.h>
#include <sonarslam/slam/mrpt_stock_baseline.h>
#include <sonarslam/slam/odometry_noise_options.h>
#include <sonarslam/slam/output_pose_options.h>
#include <sonarslam/slam/slam_options.h>
#include <sonarslam/smooth/oracle_association.h>
#include <sonarslam/smooth/smoother_options.h>

#include <cmath>
#include <exception>

namespace
{
using namespace sonarslam;

template <typename Load>
void loadCatching(Load&& load)
{
  try
  {
    load();
  }
  catch (const ConfigError& e)
  {
    sonarslam::fuzz::handled(e);
  }
}

/// 12 steps of a 16-sonar ring (ids 0..15, 22.5 degrees apart) driving along x in a 4 m x 3 m
/// room with a pole: enough for the window, the intersections and the triplets to run.
std::vector<Step> syntheticSteps()
{
  std::vector<SonarSensor> sensors;
  for (int i = 0; i < 16; ++i)
  {
    const double heading = degToRad(22.5 * i);
    sensors.push_back({i, Pose2(0.2 * std::cos(heading), 0.2 * std::sin(heading), heading)});
  }
  const auto ring = std::make_shared<const SonarRing>(sensors, degToRad(22.5), 0.15, 5.0);
  std::vector<Step> steps;
  for (std::size_t k = 0; k < 12; ++k)
  {
    Step step;
    step.index = k;
    step.time = 1700000000.0 + 0.1 * static_cast<double>(k);
    const double x = 1.0 + 0.05 * static_cast<double>(k);
    step.odometry = Pose2(x, 1.5, 0.02 * static_cast<double>(k % 3));
    step.scan.ring = ring;
    step.scan.ranges.assign(16, std::nullopt);
    for (int i = 0; i < 16; ++i)
    {
      const double heading = degToRad(22.5 * i);
      const double c = std::cos(heading), s = std::sin(heading);
      // First wall along the beam from the robot centre (walls x = 0, 4; y = 0, 3).
      double r = 1e9;
      if (c > 1e-9) r = std::min(r, (4.0 - x) / c);
      if (c < -1e-9) r = std::min(r, -x / c);
      if (s > 1e-9) r = std::min(r, 1.5 / s);
      if (s < -1e-9) r = std::min(r, -1.5 / s);
      r -= 0.2;
      if (i == 2 && k % 4 != 3) r = 0.9 + 0.01 * static_cast<double>(k);  // a pole
      if (r > 0.15 && r < 5.0) step.scan.ranges[static_cast<std::size_t>(i)] = r;
    }
    steps.push_back(std::move(step));
  }
  return steps;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  static const std::vector<Step> steps = syntheticSteps();
  mrpt::config::CConfigFileMemory config;
  try
  {
    config.setContent(fuzz::textOf(data, size));
  }
  catch (const std::exception& e)
  {
    // MRPT's own INI syntax ($env{...}, $eval{...}, @define) failing to parse: MRPT's error,
    // before any sonarslam reader runs.
    sonarslam::fuzz::handled(e);
    return 0;
  }

  loadCatching([&] { slam::SlamOptions().loadFromConfigFile(config, "slam"); });
  loadCatching([&] { slam::OdometryNoiseOptions().loadFromConfigFile(config, "odometry_noise"); });
  loadCatching([&] { slam::OutputPoseOptions().loadFromConfigFile(config, "output_pose"); });
  loadCatching([&] { slam::MrptBaselineOptions().loadFromConfigFile(config, "slam_mrpt_baseline"); });
  loadCatching([&] { smooth::SmootherOptions().loadFromConfigFile(config, "smoother"); });
  loadCatching([&] { smooth::OracleOptions().loadFromConfigFile(config, "smoother_oracle"); });
  loadCatching(
      [&] { eval::DetectionScoringOptions().loadFromConfigFile(config, "detection_scoring"); });
  loadCatching([&] { io::TextLogFormat().loadFromConfigFile(config, "text_log"); });

  detect::DetectorOptions options;
  try
  {
    options = detect::DetectorOptions::fromConfig(config);
  }
  catch (const ConfigError& e)
  {
    sonarslam::fuzz::handled(e);
    return 0;
  }
  try
  {
    detect::FeatureDetector detector(options);
    std::size_t features = 0;
    for (const Step& step : steps)
    {
      const auto found = detector.process(step);
      features += found.points.size() + found.lines.size();
    }
    volatile std::size_t sink = features;
    (void)sink;
  }
  catch (const ConfigError& e)
  {
    sonarslam::fuzz::handled(e);
  }
  catch (const ReadingStreamError& e)
  {
    sonarslam::fuzz::handled(e);
  }
  return 0;
}
