#pragma once
/// Adding entries to a metrics.json that other stages also write.

#include <nlohmann/json_fwd.hpp>

#include <string>

namespace sonarslam::smooth
{
/// Merges `additions` into the JSON object in `path` (created when absent) and writes it back
/// atomically. Objects merge recursively, so {"ate_rmse_m":{"smoother":x}} keeps the existing
/// "ate_rmse_m":{"ekf":...}; any other value in `additions` replaces the one in the file.
/// Throws std::runtime_error naming the file when it exists but is not a JSON object.
void mergeIntoMetricsJson(const std::string& path, const nlohmann::json& additions);

}  // namespace sonarslam::smooth
