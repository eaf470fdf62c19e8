#pragma once
/// Looking up and printing values of metrics.json and detection.json, whose keys are optional.

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace sonarslam::report
{
/// The value at a dotted path ("final_pose_error.ekf.x_mm"), or null when any part is absent.
const nlohmann::json* lookup(const std::optional<nlohmann::json>& document,
                             const std::string& path);

/// Any JSON value as a table cell: numbers rounded to what the key at `path` means
/// (formatQuantity with unitOfKey, quantity.h), booleans as yes/no, strings as they are,
/// arrays as "[a, b]", objects as "key=value" pairs.
std::string formatValue(const nlohmann::json& value, const std::string& path = "");

/// Every leaf of `value` as (dotted path, formatted value), in key order; arrays are leaves.
/// Each number is rounded by its path's unit.
std::vector<std::pair<std::string, std::string>> flatten(const nlohmann::json& value,
                                                         const std::string& prefix = "");

}  // namespace sonarslam::report
