#pragma once
/// metrics.json: a run's figures. slam writes it, smooth adds its entries, report reads it.
/// The entries the pipeline's callers use have typed access; the rest is the JSON document
/// (its keys are listed in the README's metrics table, "Output files").

#include <sonarslam/eval/trajectory_metrics.h>

#include <nlohmann/json.hpp>

#include <initializer_list>
#include <optional>
#include <string>

namespace sonarslam::results
{
/// The contents of metrics.json.
struct Metrics
{
  nlohmann::json document = nlohmann::json::object();

  /// Sets final_pose_error.NAME.{x_mm,y_mm,theta_deg}, ate_rmse_m.NAME and, when the path is
  /// long enough for a pair, rpe_per_m.NAME and rpe_rot_deg_per_m.NAME.
  void setTrajectory(const std::string& estimator, const eval::TrajectoryFigures& figures);
  /// Those entries of `estimator`, when metrics.json has its final pose error and ATE.
  std::optional<eval::TrajectoryFigures> trajectory(const std::string& estimator) const;

  /// The number at `path` ({"landmarks", "points"}), if there is one.
  std::optional<double> number(std::initializer_list<const char*> path) const;

  /// Merges `additions` (an object) recursively: {"ate_rmse_m":{"smoother":x}} keeps
  /// "ate_rmse_m":{"ekf":...}; any other value replaces the one there. Throws
  /// std::invalid_argument for a non-object or a null value (a null would delete a key).
  void merge(const nlohmann::json& additions);
};

/// Writes `metrics` atomically (2-space indented JSON); throws std::runtime_error naming the file.
void writeMetricsJson(const std::string& path, const Metrics& metrics);

/// Reads metrics.json; throws FormatError naming the file when it is unreadable, not JSON or
/// not an object.
Metrics readMetricsJson(const std::string& path);

/// Reads `path` (an empty Metrics when absent), merges `additions`, writes it back.
void mergeIntoMetricsJson(const std::string& path, const nlohmann::json& additions);

}  // namespace sonarslam::results
