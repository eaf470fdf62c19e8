// The sonarslam command-line program: a thin shell of subcommands over the library stages.

#include "command.h"
#include "config_sections.h"

#include <algorithm>
#include <exception>
#include <iostream>

namespace sonarslam::cli
{
std::vector<std::pair<std::string, CommandInstaller>>& commandRegistry()
{
  static std::vector<std::pair<std::string, CommandInstaller>> registry;
  return registry;
}

CommandRegistration::CommandRegistration(std::string name, CommandInstaller installer)
{
  commandRegistry().emplace_back(std::move(name), std::move(installer));
}

}  // namespace sonarslam::cli

int main(int argc, char** argv)
{
  using namespace sonarslam::cli;
  CLI::App program{
      "sonarslam: sonar feature-based SLAM with TBF point features and sonar-ring line "
      "features.\nRun 'sonarslam <command> --help' for the options of one command."};
  program.require_subcommand(1);
  auto registry = commandRegistry();
  std::sort(registry.begin(), registry.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& [name, install] : registry) install(program);
  checkConfigSectionsOfEveryCommand(program);
  try
  {
    program.parse(argc, argv);
  }
  catch (const CLI::ParseError& e)
  {
    // --help is a ParseError too (exit 0). Every other, a wrong option or a missing file named
    // on the command line, is the caller's mistake like a UsageError: exit 2, not CLI11's own
    // codes (105 for a failed check), so that a script tells usage from failure by one code.
    return program.exit(e) == 0 ? 0 : 2;
  }
  catch (const UsageError& e)
  {
    std::cerr << "sonarslam: " << e.what() << "\n";
    return 2;
  }
  catch (const std::exception& e)
  {
    std::cerr << "sonarslam: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
