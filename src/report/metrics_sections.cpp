// The report's sections drawn from metrics.json (and the files that can stand in for it).

#include "json_values.h"
#include "quantity.h"
#include "sections.h"

#include <sonarslam/core/angle.h>
#include "report/innovation_fraction.h"
#include "report/trajectory_error.h"

#include <cmath>
#include <limits>
#include <set>

namespace sonarslam::report
{
namespace
{
/// Estimators in the order the tables list them; any other key of metrics.json follows.
const std::vector<std::string> kEstimatorOrder{"odometry", "ekf", "output", "smoother",
                                               "smoother_oracle", "mrpt_stock"};

/// Keys of the object at `path` in metrics.json, known estimators first.
std::vector<std::string> estimatorKeys(const ResultFolder& folder,
                                       const std::vector<std::string>& paths)
{
  std::set<std::string> present;
  for (const auto& path : paths)
    if (const auto* node = lookup(folder.metrics, path); node && node->is_object())
      for (const auto& [key, value] : node->items()) present.insert(key);
  std::vector<std::string> keys;
  for (const auto& key : kEstimatorOrder)
    if (present.erase(key)) keys.push_back(key);
  keys.insert(keys.end(), present.begin(), present.end());
  return keys;
}

std::string cellAt(const ResultFolder& folder, const std::string& path)
{
  const auto* node = lookup(folder.metrics, path);
  return node ? formatValue(*node, path) : "-";
}

/// |x|, |y| in mm and |theta| in degrees of the last estimated pose against the truth then.
std::optional<std::array<double, 3>> finalErrorFromFiles(const Trajectory& trajectory,
                                                         const std::vector<results::StampedPose>& truth)
{
  if (trajectory.poses.empty()) return std::nullopt;
  const auto& last = trajectory.poses.back();
  const auto reference = truthAt(truth, last.time);
  if (!reference) return std::nullopt;
  return std::array<double, 3>{1000 * std::abs(last.pose.x - reference->x),
                               1000 * std::abs(last.pose.y - reference->y),
                               radToDeg(std::abs(angleDifference(last.pose.phi, reference->phi)))};
}

std::vector<std::string> row(std::initializer_list<std::string> cells) { return cells; }

}  // namespace

double fractionWithinBounds(const std::vector<results::Innovation>& rows, const std::string& type)
{
  std::size_t inside = 0, total = 0;
  for (const auto& r : rows)
  {
    if (!type.empty() && results::toString(r.type) != type) continue;
    for (int k = 0; k < r.components; ++k)
    {
      ++total;
      if (std::abs(r.innovation[k]) <= r.bound2Sigma[k]) ++inside;
    }
  }
  return total ? double(inside) / total : std::numeric_limits<double>::quiet_NaN();
}
std::string nonFiniteNote(const results::InnovationLog& log)
{
  std::string lines;
  for (std::size_t i = 0; i < log.nonFiniteLines.size() && i < 10; ++i)
    lines += (i ? ", " : "") + std::to_string(log.nonFiniteLines[i]);
  if (log.nonFiniteLines.size() > 10) lines += ", ...";
  return std::to_string(log.nonFiniteLines.size()) +
         " update(s) of innovations.csv have a NaN or infinite innovation or bound (a filter "
         "fault, such as a negative innovation variance) and are left out of the figures and "
         "fractions: line(s) " +
         lines + ".";
}

std::string estimatorLabel(const std::string& key)
{
  if (key == "mrpt_stock") return "MRPT stock EKF-SLAM (points only)";
  for (const auto& source : trajectoryFiles())
    if (source.key == key) return source.label;
  return key;
}

Section finalPoseErrorSection(const ResultFolder& folder)
{
  Section section{"Final pose error (the paper's Table I)", {}};
  Table table{
      "Final pose error: |x|, |y| and |theta| between the last estimated pose and the "
      "true final pose.",
      {"Estimate", "|x| [mm]", "|y| [mm]", "|theta| [deg]", "Source"},
      {}};
  std::set<std::string> shown;
  for (const auto& key : estimatorKeys(folder, {"final_pose_error"}))
  {
    const std::string base = "final_pose_error." + key + ".";
    table.rows.push_back(
        row({estimatorLabel(key), cellAt(folder, base + "x_mm"), cellAt(folder, base + "y_mm"),
             cellAt(folder, base + "theta_deg"), "metrics.json"}));
    shown.insert(key);
  }
  // Estimates whose errors metrics.json lacks but the trajectory files give.
  if (folder.groundTruth)
    for (const auto& trajectory : folder.trajectories)
      if (!shown.count(trajectory.source.key))
        if (const auto e = finalErrorFromFiles(trajectory, *folder.groundTruth))
          table.rows.push_back(
              row({trajectory.source.label, formatQuantity((*e)[0], Unit::Millimetres),
                   formatQuantity((*e)[1], Unit::Millimetres), formatQuantity((*e)[2], Unit::Degrees),
                   trajectory.source.file + " vs ground_truth.tum"}));
  const bool ownRows = !table.rows.empty();
  // Published figures (BSR-I robot, 5 loops of a home-like room, about 50 m), for reference.
  table.rows.push_back(row({"Paper: odometry", "218.7", "283.4", "9.6", "paper, Table I"}));
  table.rows.push_back(row({"Paper: EKF-SLAM", "29.6", "21.5", "0.5", "paper, Table I"}));
  section.blocks.emplace_back(table);
  if (!ownRows)
    section.blocks.emplace_back(
        Note{"This run's final pose errors are not shown: metrics.json has no final_pose_error and "
             "there is no ground_truth.tum to compute them from."});
  return section;
}

Section trajectoryAccuracySection(const ResultFolder& folder)
{
  Section section{"Trajectory accuracy", {}};
  const auto keys = estimatorKeys(folder, {"ate_rmse_m", "rpe_per_m"});
  if (keys.empty())
  {
    section.blocks.emplace_back(
        Note{folder.metrics ? "metrics.json has no ate_rmse_m or rpe_per_m entries."
                            : "metrics.json is not in the result folder: no ATE or RPE."});
    return section;
  }
  Table table{
      "Absolute trajectory error (RMSE of position after alignment) and relative pose "
      "error per metre driven, as computed by the eval stage (metrics.json).",
      {"Estimate", "ATE RMSE", "RPE (drift per metre)"},
      {}};
  for (const auto& key : keys)
    table.rows.push_back(row({estimatorLabel(key), cellAt(folder, "ate_rmse_m." + key),
                              cellAt(folder, "rpe_per_m." + key)}));
  section.blocks.emplace_back(table);
  // [smoother] causal_every_steps: the same estimates, and the causal optimum, over its steps.
  if (const auto* causal = lookup(folder.metrics, "causal_optimum.ate_rmse_m"); causal && causal->is_object())
  {
    Table sampled{"The causal optimum (the smoother on the measurements up to each of " +
                      cellAt(folder, "causal_optimum.samples") + " steps, every " +
                      cellAt(folder, "causal_optimum.every_steps") +
                      "): the best a filter with the EKF's measurements and associations could give at "
                      "each, against the EKF there and the smoother over the whole run. ATE over "
                      "those steps, RPE over the pairs of them 1 m apart (every step's with every 1).",
                  {"Estimate", "ATE RMSE", "EKF / this", "RPE (drift per metre)"},
                  {}};
    const auto* rpe = lookup(folder.metrics, "causal_optimum.rpe_per_m");
    const std::vector<std::pair<std::string, std::string>> labels{
        {"odometry", "odometry"},
        {"ekf", "EKF"},
        {"smoother_causal", "causal optimum"},
        {"smoother", "smoother (whole run)"},
        {"smoother_oracle_causal", "causal optimum, true associations"},
        {"smoother_oracle", "smoother, true associations (whole run)"}};
    for (const auto& [key, label] : labels)
      if (causal->contains(key) || (rpe && rpe->is_object() && rpe->contains(key)))
        sampled.rows.push_back(row({label, cellAt(folder, "causal_optimum.ate_rmse_m." + key),
                                    key == "ekf" || key == "odometry" ? "-"
                                                                      : cellAt(folder, "causal_optimum.ekf_over." + key),
                                    cellAt(folder, "causal_optimum.rpe_per_m." + key)}));
    section.blocks.emplace_back(sampled);
  }
  return section;
}

Section consistencySection(const ResultFolder& folder)
{
  Section section{"Consistency", {}};
  Table table{
      "Filter consistency: a consistent EKF keeps about 95 % of its innovations inside "
      "their 2-sigma bounds and its NEES (3 dof) mostly inside the chi-square bounds.",
      {"Figure", "Value", "Source"},
      {}};
  if (folder.innovations)
    for (const std::string type : {"", "point", "line"})
    {
      const double fraction = fractionWithinBounds(folder.innovations->rows, type);
      if (std::isnan(fraction)) continue;
      table.rows.push_back(row({"innovation components inside 2 sigma" +
                                    (type.empty() ? std::string(", all") : ", " + type + "s"),
                                formatQuantity(fraction, Unit::Percent), "innovations.csv"}));
    }
  for (const std::string group : {"innovation", "nees"})
    if (const auto* node = lookup(folder.metrics, group))
      for (const auto& [key, value] : flatten(*node, group))
        table.rows.push_back(row({key, value, "metrics.json"}));
  if (table.rows.empty())
    section.blocks.emplace_back(
        Note{"No consistency figures: innovations.csv is absent and "
             "metrics.json has no innovation or nees entries."});
  else
    section.blocks.emplace_back(table);
  if (folder.innovations && !folder.innovations->nonFiniteLines.empty())
    section.blocks.emplace_back(Note{nonFiniteNote(*folder.innovations)});
  return section;
}

Section mapAndSolverSection(const ResultFolder& folder)
{
  Section section{"Map, data association and solver", {}};
  Table table{
      "Map size, associations, smoother statistics and timing.", {"Figure", "Value", "Source"}, {}};
  auto countRows = [&](const std::optional<std::vector<results::Landmark>>& map,
                       const std::string& file) {
    if (!map) return;
    std::size_t points = 0;
    for (const auto& landmark : *map) points += landmark.type == results::LandmarkType::Point;
    table.rows.push_back(row({"point landmarks", std::to_string(points), file}));
    table.rows.push_back(row({"line landmarks", std::to_string(map->size() - points), file}));
  };
  countRows(folder.ekfMap, "map.json");
  countRows(folder.smoothedMap, "smoothed_map.json");
  for (const std::string group : {"landmarks", "associations", "smoother", "timing", "steps"})
    if (const auto* node = lookup(folder.metrics, group))
      for (const auto& [key, value] : flatten(*node, group))
        table.rows.push_back(row({key, value, "metrics.json"}));
  if (table.rows.empty())
    section.blocks.emplace_back(
        Note{"No map or solver figures: map.json, smoothed_map.json and "
             "metrics.json are all absent."});
  else
    section.blocks.emplace_back(table);
  return section;
}

}  // namespace sonarslam::report
