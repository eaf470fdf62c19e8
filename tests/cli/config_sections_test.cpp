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
    {
      if (!section.empty())
      {
        EXPECT_NE(std::find(known.begin(), known.end(), section), known.end())
            << entry.path() << " [" << section << "]";
      }
    }
  }
}

namespace
{
/// `sonarslam detect` on poles with a --config holding `ini`: it must stop with a usage error
/// (exit 2) whose message contains `message`, before writing anything.
void expectRejectedBeforeAnythingIsWritten(const std::string& name, const std::string& ini,
                                           const std::string& message)
{
  const auto folder = freshFolder(name);
  std::ofstream(folder + "/" + name + ".ini") << ini;
  const auto result = runSonarslam("detect --rawlog " + sourcePath("datasets/poles.rawlog") +
                                   " --config " + folder + "/" + name + ".ini --out " + folder +
                                   "/out");
  EXPECT_EQ(result.exitCode, 2) << result.output;
  EXPECT_NE(result.output.find(message), std::string::npos) << result.output;
  EXPECT_FALSE(std::filesystem::exists(folder + "/out/detection.json"));
}
}  // namespace

TEST(CliConfigSections, MisspeltSectionIsAnErrorBeforeAnythingIsWritten)
{
  expectRejectedBeforeAnythingIsWritten("typo", "[wall_rejektion]\nenabled = false\n",
                                        "unknown section [wall_rejektion]");
}

TEST(CliConfigSections, AKeyGivenTwiceIsAnErrorBeforeAnythingIsWritten)
{
  // MRPT would run with the second value; the user who edited the first would never know.
  expectRejectedBeforeAnythingIsWritten(
      "twice", "[tbf]\ntheta_t_deg = 30\ntheta_t_deg = 20\n",
      "twice.ini:3: [tbf] theta_t_deg is given twice (first on line 2)");
}

TEST(CliConfigSections, TheCommittedConfigurationsGiveNoKeyTwice)
{
  for (const auto& entry : std::filesystem::directory_iterator(sourcePath("config")))
  {
    if (entry.path().extension() == ".ini")
    {
      EXPECT_NO_THROW(sonarslam::rejectDuplicateKeys(entry.path().string())) << entry.path();
    }
  }
}
