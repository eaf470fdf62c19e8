#pragma once
/// How the subcommands of the `sonarslam` program register themselves.
///
/// Each subcommand lives in its own command_<name>.cpp and adds itself to the program with a
/// static CommandRegistration, so adding a stage's command touches no other file.

#include <CLI/CLI.hpp>
#include <sonarslam/core/option_reader.h>
#include <sonarslam/core/sonar_readings.h>

#include <functional>
#include <string>
#include <vector>

namespace sonarslam::cli
{
/// Adds one subcommand (its options and its callback) to the program.
using CommandInstaller = std::function<void(CLI::App& program)>;

/// Every registered subcommand, in a stable order (by name) so that --help reads the same.
std::vector<std::pair<std::string, CommandInstaller>>& commandRegistry();

/// Registers a subcommand at static-initialisation time.
struct CommandRegistration
{
  CommandRegistration(std::string name, CommandInstaller installer);
};

/// Thrown by a command for bad input; main prints it as "sonarslam <command>: <message>" and
/// exits with status 2 (1 is kept for unexpected failures).
struct UsageError : std::runtime_error
{
  using std::runtime_error::runtime_error;
};

/// Runs `detection` (the detectors over a rawlog's steps) and turns what the step stream and
/// the [ring_timing] schedule reject (time going backwards, a reading in an odometry gap, a
/// ping order that does not match the ring) into a UsageError naming the command and the
/// rawlog, before any output is written.
template <typename Detection>
auto detectingOn(const std::string& command, const std::string& rawlog, Detection&& detection)
{
  try
  {
    return detection();
  }
  catch (const ReadingStreamError& e)
  {
    throw UsageError(command + ": " + rawlog + ": " + e.what());
  }
  catch (const ConfigError& e)
  {
    throw UsageError(command + ": " + rawlog + ": " + e.what());
  }
}

}  // namespace sonarslam::cli
