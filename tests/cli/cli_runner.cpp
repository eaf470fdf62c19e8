#include "cli_runner.h"

#include <array>
#include <cstdio>
#include <filesystem>
#include <sys/wait.h>
#include <unistd.h>

namespace sonarslam::test_support
{
CommandResult runShell(const std::string& commandLine)
{
  CommandResult result;
  FILE* pipe = ::popen((commandLine + " 2>&1").c_str(), "r");
  if (!pipe) return result;
  std::array<char, 4096> buffer;
  for (std::size_t n; (n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0;)
    result.output.append(buffer.data(), n);
  const int status = ::pclose(pipe);
  result.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

CommandResult runSonarslam(const std::string& arguments)
{
  return runShell(std::string(SONARSLAM_BINARY_DIR) + "/bin/sonarslam " + arguments);
}

std::string freshFolder(const std::string& name)
{
  const auto folder = std::filesystem::temp_directory_path() /
                      ("sonarslam_cli_" + std::to_string(::getpid())) / name;
  std::filesystem::remove_all(folder);
  std::filesystem::create_directories(folder);
  return folder.string();
}

std::string sourcePath(const std::string& relative)
{
  return std::string(SONARSLAM_SOURCE_DIR) + "/" + relative;
}

}  // namespace sonarslam::test_support
