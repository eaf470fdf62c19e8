// The configurations of a batch: --config plus the --sweep grid, validated by every stage's
// options loaders (ranges, unknown keys) before any job starts.

#include <sonarslam/batch/configurations.h>
#include <sonarslam/batch/inputs.h>
#include <sonarslam/core/option_reader.h>
#include <sonarslam/detect/feature_detector.h>
#include <sonarslam/eval/detection_scoring.h>
#include <sonarslam/slam/mrpt_stock_baseline.h>
#include <sonarslam/slam/odometry_noise_options.h>
#include <sonarslam/slam/output_pose_options.h>
#include <sonarslam/slam/slam_options.h>
#include <sonarslam/smooth/oracle_association.h>
#include <sonarslam/smooth/smoother_options.h>

#include <mrpt/config/CConfigFileMemory.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace sonarslam::batch
{
namespace
{
std::string trimmed(const std::string& text)
{
  const auto first = text.find_first_not_of(" \t");
  if (first == std::string::npos) return "";
  return text.substr(first, text.find_last_not_of(" \t") - first + 1);
}

/// Every options struct the pipeline (detect, slam, smooth) reads, each with its INI section:
/// the sections of detect::DetectorOptions::fromConfig, then those slam and smooth read.
struct AllOptions
{
  detect::DetectorOptions detectors;
  eval::DetectionScoringOptions scoring;
  slam::SlamOptions slam;
  slam::OdometryNoiseOptions odometryNoise;
  slam::OutputPoseOptions outputPose;
  slam::MrptBaselineOptions mrptBaseline;
  smooth::SmootherOptions smoother;
  smooth::OracleOptions oracle;

  std::vector<std::pair<std::string, mrpt::config::CLoadableOptions*>> sections()
  {
    return {{"ring_timing", &detectors.ringTiming},
            {"input", &detectors.input},
            {"tbf", &detectors.tbf},
            {"wall_rejection", &detectors.wallRejection},
            {"line_detector", &detectors.line},
            {"motion_lines", &detectors.motionLines},
            {"detection_scoring", &scoring},
            {"slam", &slam},
            {"odometry_noise", &odometryNoise},
            {"output_pose", &outputPose},
            {"slam_mrpt_baseline", &mrptBaseline},
            {"smoother", &smoother},
            {"smoother_oracle", &oracle}};
  }
};

std::string sectionList()
{
  std::string list;
  for (const auto& s : validatedSections()) list += (list.empty() ? "" : ", ") + s;
  return list;
}

std::string withSettings(const std::string& baseText, const std::vector<Setting>& settings)
{
  mrpt::config::CConfigFileMemory ini(baseText);
  for (const auto& s : settings) ini.write(s.section, s.key, s.value);
  return ini.getContent();
}

std::string sweepText(const Setting& s) { return s.section + "." + s.key + "=" + s.value; }

/// The readable part of a configuration id.
std::string readableName(const std::string& configPath, const std::vector<Setting>& settings)
{
  if (settings.empty())
    return configPath.empty() ? "defaults" : std::filesystem::path(configPath).stem().string();
  std::string name;
  for (const auto& s : settings) name += (name.empty() ? "" : "+") + s.key + "=" + s.value;
  for (char& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c)) && std::string("=+.-_").find(c) == std::string::npos)
      c = '_';
  if (name.size() > 80) name = name.substr(0, 80);
  return name;
}
}  // namespace

SweepAxis parseSweep(const std::string& text)
{
  const auto equals = text.find('=');
  const auto dot = text.find('.');
  if (equals == std::string::npos || dot == std::string::npos || dot > equals)
    throw BatchInputError("--sweep " + text + ": expected SECTION.KEY=v1,v2,...");
  SweepAxis axis;
  axis.section = trimmed(text.substr(0, dot));
  axis.key = trimmed(text.substr(dot + 1, equals - dot - 1));
  if (axis.section.empty() || axis.key.empty())
    throw BatchInputError("--sweep " + text + ": expected SECTION.KEY=v1,v2,...");
  std::stringstream values(text.substr(equals + 1));
  for (std::string value; std::getline(values, value, ',');)
  {
    value = trimmed(value);
    if (value.empty()) throw BatchInputError("--sweep " + text + ": an empty value");
    axis.values.push_back(value);
  }
  if (axis.values.empty()) throw BatchInputError("--sweep " + text + ": no value");
  return axis;
}

const std::vector<std::string>& validatedSections()
{
  static const std::vector<std::string> names = [] {
    std::vector<std::string> list;
    AllOptions options;
    for (const auto& [section, loader] : options.sections()) list.push_back(section);
    return list;
  }();
  return names;
}

std::string effectiveIniOf(const std::string& iniText)
{
  const mrpt::config::CConfigFileMemory ini(iniText);
  std::vector<std::string> sections;
  ini.getAllSections(sections);
  const auto& known = validatedSections();
  for (const auto& section : sections)
    if (!section.empty() && section != "text_log" &&
        std::find(known.begin(), known.end(), section) == known.end())
      throw BatchInputError("unknown section [" + section + "] (the pipeline reads: " +
                            sectionList() + ")");
  // Each loader checks its ranges and rejects keys it does not know (sonarslam::OptionReader).
  AllOptions options;
  mrpt::config::CConfigFileMemory effective;
  for (const auto& [section, loader] : options.sections())
  {
    loader->loadFromConfigFile(ini, section);
    loader->saveToConfigFile(effective, section);
  }
  return effective.getContent();
}

std::vector<Configuration> makeConfigurations(const std::string& configPath,
                                              const std::vector<SweepAxis>& axes)
{
  std::string baseText;
  if (!configPath.empty())
  {
    std::ifstream in(configPath);
    if (!in) throw BatchInputError("--config " + configPath + " does not exist or cannot be read");
    std::ostringstream text;
    text << in.rdbuf();
    baseText = text.str();
  }
  try
  {
    effectiveIniOf(baseText);
  }
  catch (const std::exception& e)  // ConfigError or BatchInputError
  {
    throw BatchInputError("--config " + configPath + ": " + e.what());
  }
  // Each value alone first, so that the error names the --sweep value the loader refuses.
  for (const auto& axis : axes)
  {
    const auto& known = validatedSections();
    if (std::find(known.begin(), known.end(), axis.section) == known.end())
      throw BatchInputError("--sweep " + axis.section + "." + axis.key + ": unknown section [" +
                            axis.section + "] (sections: " + sectionList() + ")");
    for (const auto& value : axis.values)
    {
      const Setting setting{axis.section, axis.key, value};
      try
      {
        effectiveIniOf(withSettings(baseText, {setting}));
      }
      catch (const std::exception& e)
      {
        throw BatchInputError("--sweep " + sweepText(setting) + ": " + e.what());
      }
    }
  }
  // The grid, the last axis varying fastest.
  std::vector<std::vector<Setting>> grid{{}};
  for (const auto& axis : axes)
  {
    std::vector<std::vector<Setting>> next;
    for (const auto& partial : grid)
      for (const auto& value : axis.values)
      {
        auto settings = partial;
        // A key swept twice: the later axis wins (one value per key in a configuration).
        settings.erase(std::remove_if(settings.begin(), settings.end(),
                                      [&](const Setting& s) {
                                        return s.section == axis.section && s.key == axis.key;
                                      }),
                       settings.end());
        settings.push_back({axis.section, axis.key, value});
        next.push_back(std::move(settings));
      }
    grid = std::move(next);
  }
  std::vector<Configuration> configurations;
  for (const auto& settings : grid)
  {
    Configuration c;
    c.settings = settings;
    c.iniText = withSettings(baseText, settings);
    try
    {
      c.effectiveIni = effectiveIniOf(c.iniText);
    }
    catch (const std::exception& e)
    {
      std::string which;
      for (const auto& s : settings) which += " " + sweepText(s);
      throw BatchInputError("configuration" + which + ": " + e.what());
    }
    c.id = readableName(configPath, settings) + "-" + textHash(c.effectiveIni).substr(0, 8);
    // Two grid points with the same effective options (a value spelt two ways): run once.
    const bool duplicate = std::any_of(configurations.begin(), configurations.end(),
                                       [&](const Configuration& o) {
                                         return o.effectiveIni == c.effectiveIni;
                                       });
    if (!duplicate) configurations.push_back(std::move(c));
  }
  return configurations;
}

}  // namespace sonarslam::batch
