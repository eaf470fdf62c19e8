#pragma once
/// The configurations of a batch: the --config file and the grid of --sweep values on top of
/// it, each validated by the options loaders of every stage before any job starts.

#include <string>
#include <vector>

namespace sonarslam::batch
{
/// One INI key set to one value.
struct Setting
{
  std::string section, key, value;
};

/// One `--sweep SECTION.KEY=v1,v2,...` axis of the grid.
struct SweepAxis
{
  std::string section, key;
  std::vector<std::string> values;
};

/// Parses `SECTION.KEY=v1,v2,...`; throws BatchInputError naming the text when it is malformed
/// (no dot, no `=`, an empty value).
SweepAxis parseSweep(const std::string& text);

/// One configuration the batch runs every log with.
struct Configuration
{
  /// Stable, readable name: the swept key=value pairs joined by '+' (or the --config file's
  /// stem, or "defaults") and a short hash of `effectiveIni`, e.g. "theta_t_deg=10-3f2a9c01".
  std::string id;
  std::vector<Setting> settings;  ///< The swept values of this configuration (grid order).
  std::string iniText;            ///< What the jobs read: the --config file plus `settings`.
  std::string effectiveIni;       ///< Every option of every stage as loaded from `iniText`.
};

/// The sections the batch validates (those the detect, slam and smooth stages read).
const std::vector<std::string>& validatedSections();

/// Loads `iniText` through the options loaders of every stage (they check ranges and reject
/// unknown keys) and returns every option as loaded, in INI form. Throws sonarslam::ConfigError
/// from the loader that refuses a value, or BatchInputError for a section nobody reads.
std::string effectiveIniOf(const std::string& iniText);

/// Every configuration of the grid: the --config file (empty path: the built-in defaults) with
/// each combination of the axes' values, in grid order (the last axis varies fastest). Throws
/// BatchInputError naming the --sweep and the value that an options loader refuses (unknown
/// section or key, value out of range or not a number) or a --config file it refuses.
std::vector<Configuration> makeConfigurations(const std::string& configPath,
                                              const std::vector<SweepAxis>& axes);

}  // namespace sonarslam::batch
