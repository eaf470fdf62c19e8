#include "cli_runner.h"

#include <gtest/gtest.h>
#include <mrpt/config/CConfigFile.h>
#include <sonarslam/core/option_reader.h>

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

TEST(CliConfigSections, AKeyGivenTwiceIsAnErrorBeforeAnythingIsWritten)
{
  // MRPT would run with the second value; the user who edited the first would never know.
  const auto folder = freshFolder("twice");
  std::ofstream(folder + "/twice.ini") << "[tbf]\ntheta_t_deg = 30\ntheta_t_deg = 20\n";
  const auto result = runSonarslam("detect --rawlog " + sourcePath("datasets/poles.rawlog") +
                                   " --config " + folder + "/twice.ini --out " + folder + "/out");
  EXPECT_EQ(result.exitCode, 2) << result.output;
  EXPECT_NE(result.output.find("twice.ini:3: [tbf] theta_t_deg is given twice (first on line 2)"),
            std::string::npos)
      << result.output;
  EXPECT_FALSE(std::filesystem::exists(folder + "/out/detection.json"));
}

TEST(CliConfigSections, TheCommittedConfigurationsGiveNoKeyTwice)
{
  for (const auto& entry : std::filesystem::directory_iterator(sourcePath("config")))
    if (entry.path().extension() == ".ini")
      EXPECT_NO_THROW(sonarslam::rejectDuplicateKeys(entry.path().string())) << entry.path();
}
