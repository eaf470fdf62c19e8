// The summary `sonarslam run` prints after a run.

#include "pipeline/auto_settings.h"
#include <sonarslam/pipeline/pipeline.h>

#include <cstdarg>
#include <cstdio>

namespace sonarslam::pipeline
{
namespace
{
std::string number(const results::Metrics& metrics, std::initializer_list<const char*> path,
                   const char* format)
{
  const auto value = metrics.number(path);
  if (!value) return "-";
  char text[64];
  std::snprintf(text, sizeof text, format, *value);
  return text;
}

std::string line(const char* format, ...) __attribute__((format(printf, 1, 2)));
std::string line(const char* format, ...)
{
  char text[512];
  va_list arguments;
  va_start(arguments, format);
  std::vsnprintf(text, sizeof text, format, arguments);
  va_end(arguments);
  return text;
}
}  // namespace

std::string summaryText(const results::Metrics& metrics)
{
  std::string text;
  bool header = false;
  for (const char* estimate : {"odometry", "ekf", "smoother", "smoother_oracle", "mrpt_stock"})
  {
    if (!metrics.number({"final_pose_error", estimate, "x_mm"}) && !metrics.number({"ate_rmse_m", estimate}))
      continue;
    if (!header)
      text += line("\n%-16s %10s %10s %10s %10s %10s\n", "estimate", "x [mm]", "y [mm]", "th [deg]",
                   "ATE [m]", "RPE [/m]");
    header = true;
    text += line("%-16s %10s %10s %10s %10s %10s\n", estimate,
                 number(metrics, {"final_pose_error", estimate, "x_mm"}, "%.1f").c_str(),
                 number(metrics, {"final_pose_error", estimate, "y_mm"}, "%.1f").c_str(),
                 number(metrics, {"final_pose_error", estimate, "theta_deg"}, "%.2f").c_str(),
                 number(metrics, {"ate_rmse_m", estimate}, "%.4f").c_str(),
                 number(metrics, {"rpe_per_m", estimate}, "%.4f").c_str());
  }
  if (!header) text += "\nno ground truth in the log: no error figures\n";
  text += causalOptimumText(metrics);
  text += optimumNeesText(metrics);
  text += line("\nlandmarks: %s points, %s lines; %s ms per step\n",
               number(metrics, {"landmarks", "points"}, "%.0f").c_str(),
               number(metrics, {"landmarks", "lines"}, "%.0f").c_str(),
               number(metrics, {"timing", "ms_per_step"}, "%.3f").c_str());
  text += line("innovations: features inside 2 sigma %s, %s reading updates; each alone inside 2 sigma "
               "points %s, lines %s (features: 0.95 if consistent; a gated reading is inside)\n",
               number(metrics, {"innovation", "within_2sigma"}, "%.3f").c_str(),
               number(metrics, {"innovation", "reading_updates"}, "%.0f").c_str(),
               number(metrics, {"innovation", "within_2sigma_alone", "points"}, "%.3f").c_str(),
               number(metrics, {"innovation", "within_2sigma_alone", "lines"}, "%.3f").c_str());
  if (metrics.number({"innovation", "reading_rms_alone", "points"}) || metrics.number({"innovation", "reading_rms_alone", "lines"}))
    text += line("readings' innovation / own sigma, rms: points %s (%s if consistent), lines %s (%s)\n",
                 number(metrics, {"innovation", "reading_rms_alone", "points"}, "%.3f").c_str(),
                 number(metrics, {"innovation", "reading_rms_alone_if_consistent", "points"}, "%.3f").c_str(),
                 number(metrics, {"innovation", "reading_rms_alone", "lines"}, "%.3f").c_str(),
                 number(metrics, {"innovation", "reading_rms_alone_if_consistent", "lines"}, "%.3f").c_str());
  // What the auto settings became on this log (the values config.ini and metrics.json list).
  if (metrics.document.contains("resolved")) text += resolvedText(metrics.document.at("resolved"), "auto: ");
  // A map left empty although features were found: say what usually causes it.
  const auto points = metrics.number({"landmarks", "points"});
  const auto lines = metrics.number({"landmarks", "lines"});
  const auto detected = metrics.number({"associations", "lines_detected"});
  const auto detectedPoints = metrics.number({"associations", "points_detected"});
  if (points && lines && detected && detectedPoints && *points == 0 && *lines == 0 &&
      *detected + *detectedPoints > 0)
    text += "\nhint: features were found but no landmark was confirmed. On a sparse ring (8 "
            "sonars, values repeated between pings) a wall is seen once per 0.6 m per sonar: "
            "leave [slam] confirmations, tentative_max_age_steps and [tbf] window_size at auto "
            "(see config/pioneer_p3dx.ini) and see `sonarslam info` for the log's repeated "
            "values.\n";
  return text;
}

std::string causalOptimumText(const results::Metrics& metrics)
{
  const auto ekf = metrics.number({"causal_optimum", "ate_rmse_m", "ekf"});
  const auto causal = metrics.number({"causal_optimum", "ate_rmse_m", "smoother_causal"});
  const auto smoother = metrics.number({"causal_optimum", "ate_rmse_m", "smoother"});
  if (!ekf || !causal || !smoother) return "";
  std::string text = line(
      "\ncausal optimum (the smoother on the measurements up to each of %s steps, every %s): ATE there "
      "EKF %.4f m, causal optimum %.4f m, smoother %.4f m; EKF / causal optimum %s, causal optimum / "
      "smoother %.2f\n",
      number(metrics, {"causal_optimum", "samples"}, "%.0f").c_str(),
      number(metrics, {"causal_optimum", "every_steps"}, "%.0f").c_str(), *ekf, *causal, *smoother,
      number(metrics, {"causal_optimum", "ekf_over", "smoother_causal"}, "%.2f").c_str(),
      *smoother > 0 ? *causal / *smoother : 0.0);
  const auto rpe = [&](const char* key) { return metrics.number({"causal_optimum", "rpe_per_m", key}); };
  if (rpe("odometry") && rpe("ekf") && rpe("smoother_causal") && rpe("smoother"))
    text += line("RPE there (drift per metre): odometry %.4f, EKF %.4f, causal optimum %.4f, smoother %.4f\n",
                 *rpe("odometry"), *rpe("ekf"), *rpe("smoother_causal"), *rpe("smoother"));
  const auto oracle = metrics.number({"causal_optimum", "ate_rmse_m", "smoother_oracle_causal"});
  if (oracle)
    text += line("causal optimum with the true associations: %.4f m; EKF / it %s\n", *oracle,
                 number(metrics, {"causal_optimum", "ekf_over", "smoother_oracle_causal"}, "%.2f").c_str());
  return text;
}

std::string optimumNeesText(const results::Metrics& metrics)
{
  const auto at = [&](const char* key) { return metrics.number({"nees", "in_ekf_covariance", key}); };
  if (!at("ekf") || !at("smoother")) return "";
  std::string text = line("\nNEES in the EKF's covariance (3 dof; about 3 for a consistent EKF, at most that for the "
                          "optimum, which knows more): EKF %.2f, smoother %.2f",
                          *at("ekf"), *at("smoother"));
  if (at("smoother_oracle")) text += line(", smoother with the true associations %.2f", *at("smoother_oracle"));
  const auto causal = [&](const char* key) {
    return metrics.number({"causal_optimum", "nees_in_ekf_covariance", key});
  };
  if (causal("ekf") && causal("smoother_causal"))
    text += line("; at the causal optimum's steps EKF %.2f, causal optimum %.2f", *causal("ekf"),
                 *causal("smoother_causal"));
  return text + "\n";
}

}  // namespace sonarslam::pipeline
