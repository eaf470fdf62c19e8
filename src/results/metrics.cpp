#include <sonarslam/core/atomic_file.h>
#include <sonarslam/results/metrics.h>
#include <sonarslam/results/records.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace sonarslam::results
{
void Metrics::setTrajectory(const std::string& estimator, const eval::TrajectoryFigures& figures)
{
  document["final_pose_error"][estimator] = {{"x_mm", figures.finalError.xMm},
                                             {"y_mm", figures.finalError.yMm},
                                             {"theta_deg", figures.finalError.thetaDeg}};
  document["ate_rmse_m"][estimator] = figures.ateRmse;
  if (figures.rpe.pairs == 0) return;  // a path shorter than a segment: no RPE
  document["rpe_per_m"][estimator] = figures.rpe.translationRmse;
  document["rpe_rot_deg_per_m"][estimator] = figures.rpe.rotationRmseDeg;
}

std::optional<eval::TrajectoryFigures> Metrics::trajectory(const std::string& estimator) const
{
  const auto x = number({"final_pose_error", estimator.c_str(), "x_mm"});
  const auto y = number({"final_pose_error", estimator.c_str(), "y_mm"});
  const auto theta = number({"final_pose_error", estimator.c_str(), "theta_deg"});
  const auto ate = number({"ate_rmse_m", estimator.c_str()});
  if (!x || !y || !theta || !ate) return std::nullopt;
  eval::TrajectoryFigures figures;
  figures.finalError = {*x, *y, *theta};
  figures.ateRmse = *ate;
  const auto rpe = number({"rpe_per_m", estimator.c_str()});
  const auto rot = number({"rpe_rot_deg_per_m", estimator.c_str()});
  if (rpe && rot)
  {
    figures.rpe.translationRmse = *rpe;
    figures.rpe.rotationRmseDeg = *rot;
    figures.rpe.pairs = 1;  // metrics.json does not keep the count; at least one pair
  }
  return figures;
}

std::optional<double> Metrics::number(std::initializer_list<const char*> path) const
{
  const nlohmann::json* node = &document;
  for (const char* key : path)
  {
    if (!node->is_object() || !node->contains(key)) return std::nullopt;
    node = &(*node)[key];
  }
  if (!node->is_number()) return std::nullopt;
  return node->get<double>();
}

void Metrics::merge(const nlohmann::json& additions)
{
  if (!additions.is_object()) throw std::invalid_argument("metrics to merge must be a JSON object");
  // merge_patch merges objects recursively (RFC 7396); a null in `additions` would delete a
  // key, so nulls are not merge instructions here.
  const nlohmann::json flat = additions.flatten();
  for (const auto& [key, value] : flat.items())
    if (value.is_null()) throw std::invalid_argument("metrics to merge: '" + key + "' is null");
  document.merge_patch(additions);
}

void writeMetricsJson(const std::string& path, const Metrics& metrics)
{
  writeTextFileAtomically(path, metrics.document.dump(2) + "\n");
}

Metrics readMetricsJson(const std::string& path)
{
  std::ifstream in(path);
  if (!in) throw FormatError(path + ": cannot open the metrics file");
  Metrics metrics;
  try
  {
    metrics.document = nlohmann::json::parse(in);
  }
  catch (const nlohmann::json::exception& e)
  {
    throw FormatError(path + ": not valid JSON: " + e.what());
  }
  if (!metrics.document.is_object()) throw FormatError(path + ": not a JSON object");
  return metrics;
}

void mergeIntoMetricsJson(const std::string& path, const nlohmann::json& additions)
{
  Metrics metrics = std::filesystem::exists(path) ? readMetricsJson(path) : Metrics{};
  metrics.merge(additions);
  writeMetricsJson(path, metrics);
}

}  // namespace sonarslam::results
