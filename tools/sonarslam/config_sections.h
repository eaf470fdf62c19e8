#pragma once
/// The INI sections sonarslam reads, so that a misspelt section name is an error instead of a
/// section silently ignored (with every key in it).

#include <string>
#include <vector>

namespace CLI
{
class App;
}

namespace sonarslam::cli
{
/// Every section any command reads from a --config file.
const std::vector<std::string>& knownConfigSections();

/// Throws UsageError naming the file and the section when `path` has a section no command reads.
void rejectUnknownSections(const std::string& path);

/// Makes every subcommand of `program` that has a --config option check its file's sections
/// before the command runs.
void checkConfigSectionsOfEveryCommand(CLI::App& program);

}  // namespace sonarslam::cli
