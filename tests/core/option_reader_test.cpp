#include <gtest/gtest.h>
#include <mrpt/config/CConfigFileMemory.h>
#include <sonarslam/core/option_reader.h>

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
