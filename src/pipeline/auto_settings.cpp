#include "pipeline/auto_settings.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace sonarslam::pipeline
{
void AutoSettingsTally::add(const detect::StepFeatures& features)
{
  ++steps;
  freshEchoShareSum += features.freshEchoShare;
  slotsMin = steps == 1 ? features.windowSlots : std::min(slotsMin, features.windowSlots);
  slotsMax = std::max(slotsMax, features.windowSlots);
  slotsLast = features.windowSlots;
}

nlohmann::json resolvedDetectorJson(const AutoSettingsTally& tally, const detect::TbfOptions& tbf)
{
  return {{"fresh_echo_share", tally.meanFreshEchoShare()},
          {"tbf",
           {{"window_size", tally.slotsLast},
            {"window_size_min", tally.slotsMin},
            {"window_size_max", tally.slotsMax},
            {"window_size_auto", !tbf.windowSize},
            {"window_readings", tbf.windowReadings}}}};
}

nlohmann::json resolvedSlamJson(const AutoSettingsTally& tally, const detect::TbfOptions& tbf,
                                const slam::SlamOptions& slam)
{
  const int confirmations =
      slam.confirmations.value_or(slam::autoConfirmations(tally.meanFreshEchoShare()));
  nlohmann::json json = resolvedDetectorJson(tally, tbf);
  const double share = std::max(tally.meanFreshEchoShare(), 1e-3);
  json["slam"] = {{"confirmations", confirmations},
                  {"confirmations_auto", !slam.confirmations},
                  {"tentative_max_age_auto", !slam.tentativeMaxAgeSteps}};
  if (slam.tentativeMaxAgeSteps)
    json["slam"]["tentative_max_age_steps"] = *slam.tentativeMaxAgeSteps;
  else
  {
    json["slam"]["tentative_max_age_looks"] = slam::kAutoTentativeMaxAgeLooks;
    json["slam"]["tentative_max_age_steps"] = std::lround(slam::kAutoTentativeMaxAgeLooks / share);
  }
  return json;
}

std::string resolvedText(const nlohmann::json& resolved, const std::string& prefix)
{
  std::string text;
  char line[400];
  const double share = resolved.value("fresh_echo_share", 1.0);
  const auto& tbf = resolved.at("tbf");
  if (tbf.value("window_size_auto", false))
  {
    const auto last = tbf.value("window_size", 0), low = tbf.value("window_size_min", 0),
               high = tbf.value("window_size_max", 0);
    std::snprintf(line, sizeof line,
                  "%s[tbf] window_size = auto: %d slots at the end (%d-%d during the run), for "
                  "about %d fresh arcs per transducer\n",
                  prefix.c_str(), last, low, high, tbf.value("window_readings", 0));
    text += line;
  }
  if (resolved.contains("slam"))
  {
    const auto& slam = resolved.at("slam");
    if (slam.value("confirmations_auto", false))
    {
      std::snprintf(line, sizeof line,
                    "%s[slam] confirmations = auto: %d (mean fresh-echo share per step %.3f)\n",
                    prefix.c_str(), slam.value("confirmations", 0), share);
      text += line;
    }
    if (slam.value("tentative_max_age_auto", false))
    {
      std::snprintf(line, sizeof line,
                    "%s[slam] tentative_max_age_steps = auto: %d full-ring looks, about %d "
                    "steps\n",
                    prefix.c_str(), slam.value("tentative_max_age_looks", 0),
                    slam.value("tentative_max_age_steps", 0));
      text += line;
    }
  }
  return text;
}

}  // namespace sonarslam::pipeline
