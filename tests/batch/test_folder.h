#pragma once
/// A fresh folder per test, small file helpers and the error of a call, for the batch library
/// tests.

#include <sonarslam/batch/inputs.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

namespace sonarslam::batch::testing
{
/// An empty folder named after the running test.
inline std::filesystem::path freshTestFolder()
{
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const auto folder = std::filesystem::temp_directory_path() /
                      ("sonarslam_batch_" + std::to_string(::getpid())) /
                      (std::string(info->test_suite_name()) + "." + info->name());
  std::filesystem::remove_all(folder);
  std::filesystem::create_directories(folder);
  return folder;
}

/// Writes `contents` to `path`, creating its folder.
inline void writeFile(const std::filesystem::path& path, const std::string& contents)
{
  std::filesystem::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << contents;
}

/// The message of the BatchInputError `f` throws (empty when it throws none).
template <typename F>
std::string errorOf(F&& f)
{
  try
  {
    f();
  }
  catch (const BatchInputError& e)
  {
    return e.what();
  }
  return "";
}

inline std::string readFile(const std::filesystem::path& path)
{
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
}  // namespace sonarslam::batch::testing
