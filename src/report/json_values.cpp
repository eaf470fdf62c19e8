#include "json_values.h"
#include "quantity.h"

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

std::string formatValue(const nlohmann::json& value, const std::string& path)
{
  if (value.is_number()) return formatQuantity(value.get<double>(), unitOfKey(path));
  if (value.is_boolean()) return value.get<bool>() ? "yes" : "no";
  if (value.is_string()) return value.get<std::string>();
  if (value.is_null()) return "-";
  std::string text;
  if (value.is_array())
  {
    for (const auto& element : value) text += (text.empty() ? "" : ", ") + formatValue(element, path);
    return "[" + text + "]";
  }
  for (const auto& [key, element] : value.items())
    text += (text.empty() ? "" : ", ") + key + "=" + formatValue(element, path + "." + key);
  return text;
}

std::vector<std::pair<std::string, std::string>> flatten(const nlohmann::json& value,
                                                         const std::string& prefix)
{
  std::vector<std::pair<std::string, std::string>> leaves;
  if (!value.is_object())
  {
    leaves.emplace_back(prefix, formatValue(value, prefix));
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
