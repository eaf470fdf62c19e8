#pragma once
// Reading a stage's sections from a --config file (internal to the pipeline stage).

#include <sonarslam/core/option_reader.h>
#include <sonarslam/pipeline/pipeline.h>

#include <mrpt/config/CConfigFile.h>

#include <filesystem>
#include <string>

namespace sonarslam::pipeline
{
/// Calls `load(file)` with the INI file at `path`; a missing file and what the option loaders
/// reject (ConfigError: unknown or out-of-range keys) become an InputError starting with
/// "`command`: ". An empty path loads nothing: the built-in defaults.
template <typename Load>
void loadConfigFile(const std::string& command, const std::string& path, Load&& load)
{
  if (path.empty()) return;
  if (!std::filesystem::is_regular_file(path))
    throw InputError(command + ": config file " + path + " does not exist");
  try
  {
    rejectDuplicateKeys(path);
    mrpt::config::CConfigFile file(path);
    load(file);
  }
  catch (const ConfigError& e)
  {
    throw InputError(command + ": " + e.what());
  }
}

}  // namespace sonarslam::pipeline
