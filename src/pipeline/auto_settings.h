#pragma once
/// What the `auto` settings of the detectors and the tentative list became on a run
/// ([tbf] window_size, [slam] confirmations and tentative_max_age_steps): the `resolved`
/// entry of detection.json and metrics.json, the comment at the end of config.ini, and the
/// line `sonarslam run` prints.

#include <sonarslam/detect/features.h>
#include <sonarslam/detect/tbf_options.h>
#include <sonarslam/slam/slam_options.h>

#include <nlohmann/json.hpp>

#include <cstddef>
#include <string>

namespace sonarslam::pipeline
{
/// The per-step figures behind the auto settings, gathered over a run's StepFeatures.
struct AutoSettingsTally
{
  std::size_t steps = 0;
  double freshEchoShareSum = 0;  ///< Sum of StepFeatures::freshEchoShare.
  std::size_t slotsMin = 0, slotsMax = 0, slotsLast = 0;  ///< StepFeatures::windowSlots.

  void add(const detect::StepFeatures& features);
  double meanFreshEchoShare() const { return steps ? freshEchoShareSum / double(steps) : 1.0; }
};

/// {"fresh_echo_share": mean, "tbf": {"window_size": last, "window_size_min", "window_size_max",
/// "window_size_auto", "window_readings"}}.
nlohmann::json resolvedDetectorJson(const AutoSettingsTally& tally, const detect::TbfOptions& tbf);

/// resolvedDetectorJson plus "slam": {"confirmations", "confirmations_auto",
/// "tentative_max_age_steps" (with auto: the looks over the mean share, rounded),
/// "tentative_max_age_looks" (auto only), "tentative_max_age_auto"}; with auto, the
/// confirmations are what the tentative list used at the end of the run (slam::
/// autoConfirmations of the run's mean share, as the list computes it).
nlohmann::json resolvedSlamJson(const AutoSettingsTally& tally, const detect::TbfOptions& tbf,
                                const slam::SlamOptions& slam);

/// One line per auto setting in `resolved` (from resolvedSlamJson or resolvedDetectorJson),
/// each starting with `prefix`; empty when nothing was auto.
std::string resolvedText(const nlohmann::json& resolved, const std::string& prefix);

}  // namespace sonarslam::pipeline
