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

TEST(SlamOdometryNoise, ARandomWalksVarianceOverAMetreDoesNotDependOnHowThePathIsCut)
{
  // 1 m straight in n equal increments, then 1 rad turned in place in n: the increments'
  // variances add up to sigma_per_m^2 (sigma_theta_per_rad^2, sigma_xy_per_rad^2) for any n
  // under random_walk, and to sigma_per_m^2 / n under linear: a linear model measured at one
  // log rate is n times too confident at n times that rate.
  OdometryNoiseModel walk;
  walk.growth = OdometryNoiseGrowth::RandomWalk;
  walk.sigmaXyPerM = 0.004, walk.sigmaXyPerRad = 0.002, walk.sigmaThetaPerRad = 0.01;
  walk.sigmaThetaPerM = 0.02, walk.sigmaXyMin = 1e-7, walk.sigmaThetaMin = 1e-7;
  OdometryNoiseModel linear = walk;
  linear.growth = OdometryNoiseGrowth::Linear;
  for (const int n : {1, 10, 100})
  {
    Eigen::Matrix3d walkDrive = Eigen::Matrix3d::Zero(), walkTurn = walkDrive, linearDrive = walkDrive;
    for (int k = 0; k < n; ++k)
    {
      walkDrive += walk.incrementCovariance(1.0 / n, 0.0, 0.0);
      walkTurn += walk.incrementCovariance(0.0, 0.0, 1.0 / n);
      linearDrive += linear.incrementCovariance(1.0 / n, 0.0, 0.0);
    }
    EXPECT_NEAR(walkDrive(0, 0), 0.004 * 0.004, 1e-15) << n;
    EXPECT_NEAR(walkDrive(1, 1), 0.004 * 0.004, 1e-15) << n;
    EXPECT_NEAR(walkDrive(2, 2), 0.02 * 0.02, 1e-15) << n;
    EXPECT_NEAR(walkTurn(0, 0), 0.002 * 0.002, 1e-15) << n;
    EXPECT_NEAR(walkTurn(2, 2), 0.01 * 0.01, 1e-15) << n;
    EXPECT_NEAR(linearDrive(0, 0), 0.004 * 0.004 / n, 1e-15) << n;
  }
  // Driving and turning at once: the variances of the two terms add, sqrt(0.02^2 x 0.25 +
  // 0.01^2 x 0.5) = 0.0122 rad for 0.25 m turning 0.5 rad; linear adds the sigmas,
  // 0.01 x 0.5 + 0.02 x 0.25 = 0.01.
  EXPECT_NEAR(std::sqrt(walk.incrementCovariance(0.25, 0.0, 0.5)(2, 2)), std::sqrt(0.0001 + 0.00005), 1e-15);
  EXPECT_NEAR(std::sqrt(linear.incrementCovariance(0.25, 0.0, 0.5)(2, 2)), 0.01, 1e-15);
  // Turning in place: linear's position sigma is sigma_xy_per_rad x |dtheta| (0.002 x 0.5), the
  // walk's sqrt(0.002^2 x 0.5).
  EXPECT_NEAR(std::sqrt(linear.incrementCovariance(0.0, 0.0, 0.5)(0, 0)), 0.001, 1e-15);
  EXPECT_NEAR(std::sqrt(walk.incrementCovariance(0.0, 0.0, 0.5)(0, 0)), std::sqrt(0.000002), 1e-15);
  // Below the floors, the floors.
  walk.sigmaXyMin = 1e-3, walk.sigmaThetaMin = 2e-3;
  const Eigen::Matrix3d still = walk.incrementCovariance(0.0, 0.0, 0.0);
  EXPECT_NEAR(std::sqrt(still(0, 0)), 1e-3, 1e-15);
  EXPECT_NEAR(std::sqrt(still(2, 2)), 2e-3, 1e-15);
}

TEST(SlamOdometryNoise, TheGrowthIsReadAndWrittenByItsWord)
{
  mrpt::config::CConfigFileMemory file(std::string(
      "[odometry_noise]\ngrowth = random_walk\nsigma_xy_per_m = 0.0004\nsigma_xy_per_rad = 0.001\n"
      "sigma_theta_per_rad = 0.0009\nsigma_theta_per_m = 0.002\nsigma_xy_min = 1e-5\nsigma_theta_min = 3e-5\n"));
  OdometryNoiseOptions o;
  o.loadFromConfigFile(file, "odometry_noise");
  EXPECT_EQ(o.model.growth, OdometryNoiseGrowth::RandomWalk);
  EXPECT_EQ(o.model.sigmaXyPerRad, 0.001);
  mrpt::config::CConfigFileMemory written;
  o.saveToConfigFile(written, "odometry_noise");
  EXPECT_EQ(written.read_string("odometry_noise", "growth", ""), "random_walk");
  // What it writes it reads back (a run's config.ini is a config).
  OdometryNoiseOptions again;
  again.loadFromConfigFile(written, "odometry_noise");
  EXPECT_EQ(again.model.growth, o.model.growth);
  EXPECT_EQ(again.model.sigmas(), o.model.sigmas());
  // A walk without its own sigmas would read the linear defaults as a walk's: refused, with
  // the keys it lacks.
  mrpt::config::CConfigFileMemory bare(std::string("[odometry_noise]\ngrowth = random_walk\nsigma_xy_per_m = 0.0004\n"));
  try
  {
    o.loadFromConfigFile(bare, "odometry_noise");
    FAIL() << "a walk without its sigmas accepted";
  }
  catch (const ConfigError& e)
  {
    EXPECT_NE(std::string(e.what()).find("missing: sigma_xy_per_rad, sigma_theta_per_rad"), std::string::npos)
        << e.what();
    EXPECT_EQ(std::string(e.what()).find("sigma_xy_per_m,"), std::string::npos) << e.what();
  }
  mrpt::config::CConfigFileMemory bad(std::string("[odometry_noise]\ngrowth = sqrt\n"));
  try
  {
    o.loadFromConfigFile(bad, "odometry_noise");
    FAIL() << "growth = sqrt accepted";
  }
  catch (const ConfigError& e)
  {
    // The error names the key and the words it takes.
    EXPECT_NE(std::string(e.what()).find("growth"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("random_walk"), std::string::npos) << e.what();
  }
}
