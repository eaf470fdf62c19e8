#include "cli_runner.h"

#include <gtest/gtest.h>
#include <mrpt/config/CConfigFile.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

using namespace sonarslam::test_support;

namespace sonarslam::cli
{
const std::vector<std::string>& knownConfigSections();
}

TEST(CliConfigSections, EverySectionOfTheShippedConfigsIsRead)
{
  // A section no command reads would be silently ignored with every key in it.
  const auto& known = sonarslam::cli::knownConfigSections();
  for (const auto& entry : std::filesystem::directory_iterator(sourcePath("config")))
  {
    if (entry.path().extension() != ".ini") continue;
    std::vector<std::string> sections;
    mrpt::config::CConfigFile(entry.path().string()).getAllSections(sections);
    for (const auto& section : sections)
      if (!section.empty())
        EXPECT_NE(std::find(known.begin(), known.end(), section), known.end())
            << entry.path() << " [" << section << "]";
  }
}

TEST(CliConfigSections, MisspeltSectionIsAnErrorBeforeAnythingIsWritten)
{
  const auto folder = freshFolder("sections");
  std::ofstream(folder + "/typo.ini") << "[wall_rejektion]\nenabled = false\n";
  const auto result = runSonarslam("detect --rawlog " + sourcePath("datasets/poles.rawlog") +
                                   " --config " + folder + "/typo.ini --out " + folder + "/out");
  EXPECT_EQ(result.exitCode, 2) << result.output;
  EXPECT_NE(result.output.find("unknown section [wall_rejektion]"), std::string::npos)
      << result.output;
  EXPECT_FALSE(std::filesystem::exists(folder + "/out/detection.json"));
}
