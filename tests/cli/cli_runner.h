#pragma once
/// Runs the sonarslam program the way a user would, and captures what it prints.

#include <string>

namespace sonarslam::test_support
{
/// What one run printed (stdout and stderr together) and its exit status.
struct CommandResult
{
  int exitCode = -1;
  std::string output;
};

/// Runs `build/bin/sonarslam <arguments>` through the shell.
CommandResult runSonarslam(const std::string& arguments);

/// Runs any shell command line.
CommandResult runShell(const std::string& commandLine);

/// A fresh empty folder for one test's outputs.
std::string freshFolder(const std::string& name);

/// A committed file of the repository, by its path from the top.
std::string sourcePath(const std::string& relative);

}  // namespace sonarslam::test_support
