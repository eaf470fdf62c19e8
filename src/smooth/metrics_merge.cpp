#include <sonarslam/core/atomic_file.h>
#include <sonarslam/smooth/metrics_merge.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace sonarslam::smooth
{
void mergeIntoMetricsJson(const std::string& path, const nlohmann::json& additions)
{
  if (!additions.is_object())
    throw std::invalid_argument("metrics to merge into " + path + " must be a JSON object");
  nlohmann::json metrics = nlohmann::json::object();
  if (std::filesystem::exists(path))
  {
    std::ifstream in(path);
    if (!in) throw std::runtime_error(path + ": cannot open the metrics file");
    try
    {
      metrics = nlohmann::json::parse(in);
    }
    catch (const nlohmann::json::parse_error& e)
    {
      throw std::runtime_error(path + ": not valid JSON: " + e.what());
    }
    if (!metrics.is_object()) throw std::runtime_error(path + ": not a JSON object");
  }
  // merge_patch merges objects recursively (RFC 7396); a null in `additions` would delete a
  // key, so nulls are not merge instructions here.
  const nlohmann::json flat = additions.flatten();
  for (const auto& [key, value] : flat.items())
    if (value.is_null())
      throw std::invalid_argument("metrics to merge into " + path + ": '" + key + "' is null");
  metrics.merge_patch(additions);
  writeTextFileAtomically(path, metrics.dump(2) + "\n");
}

}  // namespace sonarslam::smooth
