#include <gtest/gtest.h>
#include <mrpt/config/CConfigFileMemory.h>
#include <sonarslam/core/option_reader.h>

#include <fstream>

using namespace sonarslam;

namespace
{
mrpt::config::CConfigFileMemory ini(const std::string& text)
{
  return mrpt::config::CConfigFileMemory(text);
}
}  // namespace

TEST(OptionReader, ReadsValuesAndKeepsDefaultsForMissingKeys)
{
  const auto config = ini("[tbf]\ntheta_t_deg = 30\nenabled = false\nmode = tangent\n");
  OptionReader in(config, "tbf");
  EXPECT_DOUBLE_EQ(in.real("theta_t_deg", 10.0, 0.0, 90.0), 30.0);
  EXPECT_DOUBLE_EQ(in.real("window_size", 8.0, 1.0, 100.0), 8.0);  // absent: default
  EXPECT_FALSE(in.flag("enabled", true));
  EXPECT_EQ(in.choice("mode", "centerline", {"centerline", "tangent"}), "tangent");
  EXPECT_NO_THROW(in.rejectUnknownKeys());
}

TEST(OptionReader, UnknownKeyIsAnErrorNamingSectionAndKey)
{
  const auto config = ini("[tbf]\ntheta_t_dg = 30\n");  // typo of theta_t_deg
  OptionReader in(config, "tbf");
  in.real("theta_t_deg", 10.0, 0.0, 90.0);
  try
  {
    in.rejectUnknownKeys();
    FAIL() << "typo accepted";
  }
  catch (const ConfigError& e)
  {
    EXPECT_NE(std::string(e.what()).find("[tbf]"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("theta_t_dg"), std::string::npos) << e.what();
  }
}

TEST(OptionReader, OutOfRangeAndNonNumericValuesAreErrors)
{
  const auto config = ini("[tbf]\ntheta_t_deg = 120\ncount = 2.5\nd = abc\nflag = maybe\n");
  OptionReader in(config, "tbf");
  EXPECT_THROW(in.real("theta_t_deg", 10.0, 0.0, 90.0), ConfigError);
  EXPECT_THROW(in.integer("count", 3, 1, 10), ConfigError);
  EXPECT_THROW(in.real("d", 1.0, 0.0, 5.0), ConfigError);
  EXPECT_THROW(in.flag("flag", true), ConfigError);
  EXPECT_THROW(in.choice("theta_t_deg", "a", {"a", "b"}), ConfigError);
}

namespace
{
enum class Fit
{
  Centerline,
  Tangent
};
constexpr EnumNames<Fit, 2> kFitNames{{{"centerline", Fit::Centerline}, {"tangent", Fit::Tangent}}};
}  // namespace

// An enum option is read as its value, written as its word, and an unknown word is an error
// listing the table's words (the table is the only place the words are spelled).
TEST(OptionReader, EnumChoiceReadsTheTablesWords)
{
  const auto config = ini("[line_detector]\nfit = tangent\nother = hybrid\n");
  OptionReader in(config, "line_detector");
  EXPECT_EQ(in.choice("fit", Fit::Centerline, kFitNames), Fit::Tangent);
  EXPECT_EQ(in.choice("absent", Fit::Centerline, kFitNames), Fit::Centerline);  // the default
  try
  {
    in.choice("other", Fit::Centerline, kFitNames);
    FAIL() << "hybrid is not in the table";
  }
  catch (const ConfigError& e)
  {
    const std::string message = e.what();
    EXPECT_NE(message.find("[line_detector] other"), std::string::npos) << message;
    EXPECT_NE(message.find("'hybrid' is not one of: centerline, tangent"), std::string::npos)
        << message;
  }
  EXPECT_EQ(toString(Fit::Tangent, kFitNames), "tangent");
  EXPECT_EQ(fromString("centerline", kFitNames), Fit::Centerline);
  EXPECT_FALSE(fromString("Tangent", kFitNames).has_value());  // words are case-sensitive
  EXPECT_THROW(toString(static_cast<Fit>(7), kFitNames), std::logic_error);  // not in the table
}

namespace
{
std::string writtenIni(const std::string& name, const std::string& text)
{
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}
}  // namespace

TEST(OptionReader, KeyGivenTwiceInASectionIsAnErrorNamingBothLines)
{
  // MRPT keeps the last value of a repeated key (checked: `confirmations = 2` then `= 5` runs
  // with 5), so an edit of the first line would silently change nothing. Keys and sections
  // compare without case, as MRPT reads them, and a section opened again is the same section.
  const std::string path = writtenIni(
      "twice.ini", "[slam]\nconfirmations = 2\n; comment = 1\n[tbf]\ntheta_t_deg = 20\n"
                   "[SLAM]\nConfirmations = 5\n");
  try
  {
    rejectDuplicateKeys(path);
    FAIL() << "a repeated key was accepted";
  }
  catch (const ConfigError& e)
  {
    const std::string message = e.what();
    EXPECT_NE(message.find(path + ":7:"), std::string::npos) << message;  // the second
    EXPECT_NE(message.find("[SLAM] Confirmations"), std::string::npos) << message;
    EXPECT_NE(message.find("first on line 2"), std::string::npos) << message;
  }
}

TEST(OptionReader, OneKeyInTwoSectionsIsNoDuplicate)
{
  // [slam] and [smoother] both have a radius key of their own; comments repeat keys freely.
  const std::string path = writtenIni(
      "distinct.ini", "[slam]\nmerge_chi2_probability = 0.99\n;merge_chi2_probability = 1\n"
                      "[smoother]\nmerge_chi2_probability = 0.9\n");
  EXPECT_NO_THROW(rejectDuplicateKeys(path));
}
