#include "json_values.h"

#include <cmath>
#include <cstdio>

namespace sonarslam::report
{
const nlohmann::json* lookup(const std::optional<nlohmann::json>& document, const std::string& path)
{
  if (!document) return nullptr;
  const nlohmann::json* node = &*document;
  std::size_t start = 0;
  while (start <= path.size())
  {
    const std::size_t dot = path.find('.', start);
    const std::string key = path.substr(start, dot == std::string::npos ? dot : dot - start);
    if (!node->is_object() || !node->contains(key)) return nullptr;
    node = &(*node)[key];
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return node;
}

std::string formatNumber(double value)
{
  if (!std::isfinite(value)) return "-";
  char text[32];
  if (value == std::floor(value) && std::abs(value) < 1e9)
    std::snprintf(text, sizeof text, "%.0f", value);
  else
    std::snprintf(text, sizeof text, "%.5g", value);
  return text;
}

std::string formatValue(const nlohmann::json& value)
{
  if (value.is_number()) return formatNumber(value.get<double>());
  if (value.is_boolean()) return value.get<bool>() ? "yes" : "no";
  if (value.is_string()) return value.get<std::string>();
  if (value.is_null()) return "-";
  std::string text;
  if (value.is_array())
  {
    for (const auto& element : value) text += (text.empty() ? "" : ", ") + formatValue(element);
    return "[" + text + "]";
  }
  for (const auto& [key, element] : value.items())
    text += (text.empty() ? "" : ", ") + key + "=" + formatValue(element);
  return text;
}

std::vector<std::pair<std::string, std::string>> flatten(const nlohmann::json& value,
                                                         const std::string& prefix)
{
  std::vector<std::pair<std::string, std::string>> leaves;
  if (!value.is_object())
  {
    leaves.emplace_back(prefix, formatValue(value));
    return leaves;
  }
  for (const auto& [key, element] : value.items())
  {
    auto inner = flatten(element, prefix.empty() ? key : prefix + "." + key);
    leaves.insert(leaves.end(), inner.begin(), inner.end());
  }
  return leaves;
}

}  // namespace sonarslam::report
