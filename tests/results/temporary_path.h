#pragma once
/// A fresh path per test in the system's temporary folder (per process: two test runs at once,
/// e.g. two checkouts on one machine, never share it).

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <unistd.h>

namespace sonarslam::test_support
{
inline std::string temporaryPath(const std::string& name)
{
  const auto* test = ::testing::UnitTest::GetInstance()->current_test_info();
  const auto dir = std::filesystem::temp_directory_path() /
                   ("sonarslam_results_" + std::to_string(::getpid())) /
                   (std::string(test->test_suite_name()) + "_" + test->name());
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}
}  // namespace sonarslam::test_support
