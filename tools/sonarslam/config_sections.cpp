#include "config_sections.h"

#include "command.h"

#include <mrpt/config/CConfigFile.h>
#include <sonarslam/core/option_reader.h>

#include <algorithm>

namespace sonarslam::cli
{
const std::vector<std::string>& knownConfigSections()
{
  static const std::vector<std::string> sections = {
      "ring_timing",  "input",          "motion_lines",                               // readings
      "tbf",          "wall_rejection", "line_detector",      "detection_scoring",  // detect
      "slam",         "odometry_noise", "slam_mrpt_baseline", "output_pose",        // slam
      "smoother",     "smoother_oracle",                                            // smooth
      "text_log"};                                                                  // import-text
  return sections;
}

void rejectUnknownSections(const std::string& path)
{
  try
  {
    rejectDuplicateKeys(path);
  }
  catch (const ConfigError& e)
  {
    throw UsageError(e.what());
  }
  const mrpt::config::CConfigFile file(path);
  std::vector<std::string> sections;
  file.getAllSections(sections);
  const auto& known = knownConfigSections();
  for (const auto& section : sections)
  {
    if (section.empty() || std::find(known.begin(), known.end(), section) != known.end())
      continue;
    std::string list;
    for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
    throw UsageError(path + ": unknown section [" + section + "] (sonarslam reads: " + list + ")");
  }
}

void checkConfigSectionsOfEveryCommand(CLI::App& program)
{
  for (CLI::App* command : program.get_subcommands({}))
  {
    CLI::Option* config = command->get_option_no_throw("--config");
    if (!config) continue;
    command->parse_complete_callback([config] {
      if (config->count() > 0) rejectUnknownSections(config->as<std::string>());
    });
  }
}

}  // namespace sonarslam::cli
