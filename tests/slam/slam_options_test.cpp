// The [slam] and [odometry_noise] sections: defaults equal config/default.ini, strict reading.

#include <sonarslam/core/option_reader.h>
#include <sonarslam/slam/mrpt_stock_baseline.h>
#include <sonarslam/slam/odometry_noise_options.h>
#include <sonarslam/slam/output_pose_options.h>
#include <sonarslam/slam/slam_options.h>

#include <mrpt/config/CConfigFile.h>
#include <mrpt/config/CConfigFileMemory.h>
#include <gtest/gtest.h>

using namespace sonarslam;
using namespace sonarslam::slam;

namespace
{
const std::string kDefaultIni = std::string(SONARSLAM_SOURCE_DIR) + "/config/default.ini";

/// The options in `section` of default.ini, read and written back, equal the code's defaults
/// written the same way; and the file spells out every key (none left to the code's default).
template <typename Options>
void expectDefaultsEqualTheFile(const std::string& section)
{
  mrpt::config::CConfigFile file(kDefaultIni);
  Options fromFile;
  fromFile.loadFromConfigFile(file, section);
  mrpt::config::CConfigFileMemory codeDefaults, fileValues;
  Options{}.saveToConfigFile(codeDefaults, section);
  fromFile.saveToConfigFile(fileValues, section);
  EXPECT_EQ(codeDefaults.getContent(), fileValues.getContent()) << section;
  std::vector<std::string> keys;
  codeDefaults.getAllKeys(section, keys);
  for (const auto& k : keys) EXPECT_TRUE(file.keyExists(section, k)) << section << " " << k;
}
}  // namespace

TEST(SlamOptions, DefaultsInCodeEqualDefaultIni)
{
  expectDefaultsEqualTheFile<SlamOptions>("slam");
  expectDefaultsEqualTheFile<OdometryNoiseOptions>("odometry_noise");
  expectDefaultsEqualTheFile<MrptBaselineOptions>("slam_mrpt_baseline");
  expectDefaultsEqualTheFile<OutputPoseOptions>("output_pose");
}

TEST(SlamOptions, UnknownKeysAndOutOfRangeValuesAreErrors)
{
  mrpt::config::CConfigFileMemory typo(std::string("[slam]\nconfirmation = 3\n"));
  SlamOptions o;
  EXPECT_THROW(o.loadFromConfigFile(typo, "slam"), ConfigError);
  mrpt::config::CConfigFileMemory range(std::string("[slam]\njoint_chi2_probability = 1.0\n"));
  EXPECT_THROW(o.loadFromConfigFile(range, "slam"), ConfigError);
  mrpt::config::CConfigFileMemory method(std::string("[slam]\nupdate_method = magic\n"));
  EXPECT_THROW(o.loadFromConfigFile(method, "slam"), ConfigError);
  mrpt::config::CConfigFileMemory floor(std::string("[odometry_noise]\nsigma_xy_min = 0\n"));
  OdometryNoiseOptions n;
  EXPECT_THROW(n.loadFromConfigFile(floor, "odometry_noise"), ConfigError);
  OutputPoseOptions output;
  mrpt::config::CConfigFileMemory outputTypo(std::string("[output_pose]\nmax_correction_m_per_metre = 0.1\n"));
  EXPECT_THROW(output.loadFromConfigFile(outputTypo, "output_pose"), ConfigError);
  mrpt::config::CConfigFileMemory outputMode(std::string("[output_pose]\ncorrection = smooth\n"));
  EXPECT_THROW(output.loadFromConfigFile(outputMode, "output_pose"), ConfigError);
  mrpt::config::CConfigFileMemory outputRange(std::string("[output_pose]\nreset_deg = 200\n"));
  EXPECT_THROW(output.loadFromConfigFile(outputRange, "output_pose"), ConfigError);
}

TEST(SlamOdometryNoise, ModelFollowsItsFormula)
{
  OdometryNoiseModel m;  // 0.003 m/m, 0.005 rad/rad, 0.015 rad/m, floors 3e-5 m, 1e-4 rad
  // 1 m straight: sigma_xy = 0.003, sigma_theta = 0.015.
  const Eigen::Matrix3d c = m.incrementCovariance(0.6, 0.8, 0.0);
  EXPECT_NEAR(std::sqrt(c(0, 0)), 0.003, 1e-15);
  EXPECT_NEAR(std::sqrt(c(2, 2)), 0.015, 1e-15);
  // Turning on the spot by 0.5 rad: the xy floor, and 0.005 * 0.5 = 0.0025 rad.
  const Eigen::Matrix3d t = m.incrementCovariance(0.0, 0.0, -0.5);
  EXPECT_NEAR(std::sqrt(t(1, 1)), 0.00003, 1e-15);
  EXPECT_NEAR(std::sqrt(t(2, 2)), 0.0025, 1e-15);
  EXPECT_DOUBLE_EQ(t(0, 1), 0.0);
  // A 1 mm step straight ahead: 0.003 * 0.001 = 3e-6 m is below the floor, so the floor; its
  // heading, 0.015 * 0.001 = 1.5e-5 rad, likewise.
  const Eigen::Matrix3d s = m.incrementCovariance(0.001, 0.0, 0.0);
  EXPECT_NEAR(std::sqrt(s(0, 0)), 0.00003, 1e-15);
  EXPECT_NEAR(std::sqrt(s(2, 2)), 0.0001, 1e-15);
}
