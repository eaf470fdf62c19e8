#include "pipeline/config_json.h"

#include <mrpt/config/CConfigFileBase.h>
#include <sonarslam/core/number_text.h>

namespace sonarslam::pipeline
{
nlohmann::json configAsJson(const mrpt::config::CConfigFileBase& config)
{
  std::vector<std::string> sections;
  config.getAllSections(sections);
  nlohmann::json json = nlohmann::json::object();
  for (const auto& section : sections)
  {
    std::vector<std::string> keys;
    config.getAllKeys(section, keys);
    for (const auto& key : keys)
    {
      const std::string text = config.read_string(section, key, "");
      if (text == "true" || text == "false")
        json[section][key] = text == "true";
      else if (const auto number = parseNumber(text))
        json[section][key] = *number;
      else
        json[section][key] = text;
    }
  }
  return json;
}

}  // namespace sonarslam::pipeline
