#include <gtest/gtest.h>
#include <mrpt/config/CConfigFile.h>
#include <mrpt/config/CConfigFileMemory.h>
#include <sonarslam/core/angle.h>
#include <sonarslam/core/option_reader.h>
#include <sonarslam/smooth/odometry_noise_model.h>
#include <sonarslam/smooth/oracle_association.h>
#include <sonarslam/smooth/smoother_options.h>

using namespace sonarslam;
using namespace sonarslam::smooth;

// The defaults in code must be the values of config/default.ini's smooth block.
TEST(SmoothOptions, DefaultsEqualTheDefaultIni)
{
  const mrpt::config::CConfigFile ini(std::string(SONARSLAM_SOURCE_DIR) + "/config/default.ini");
  const SmootherOptions code;
  SmootherOptions file;
  file.loss = "?";  // so that a key missing from the file shows as a difference
  file.loadFromConfigFile(ini, "smoother");
  EXPECT_EQ(file.loss, code.loss);
  EXPECT_DOUBLE_EQ(file.lossScale, code.lossScale);
  EXPECT_EQ(file.maxIterations, code.maxIterations);
  EXPECT_DOUBLE_EQ(file.functionTolerance, code.functionTolerance);
  EXPECT_DOUBLE_EQ(file.gradientTolerance, code.gradientTolerance);
  EXPECT_DOUBLE_EQ(file.parameterTolerance, code.parameterTolerance);
  EXPECT_EQ(file.linearSolver, code.linearSolver);
  EXPECT_EQ(file.threads, code.threads);
  EXPECT_EQ(file.landmarkCovariance, code.landmarkCovariance);
  for (const char* key : {"loss", "loss_scale", "max_iterations", "function_tolerance",
                          "gradient_tolerance", "parameter_tolerance", "linear_solver", "threads",
                          "landmark_covariance"})
    EXPECT_TRUE(ini.keyExists("smoother", key)) << key;

  const OracleOptions oracleCode;
  OracleOptions oracleFile;
  oracleFile.pointGate = -1;
  oracleFile.loadFromConfigFile(ini, "smoother_oracle");
  EXPECT_DOUBLE_EQ(oracleFile.pointGate, oracleCode.pointGate);
  EXPECT_DOUBLE_EQ(oracleFile.lineRhoGate, oracleCode.lineRhoGate);
  EXPECT_NEAR(oracleFile.lineAlphaGate, oracleCode.lineAlphaGate, 1e-15);
  EXPECT_DOUBLE_EQ(oracleFile.lineEndMargin, oracleCode.lineEndMargin);
  for (const char* key : {"point_gate", "line_rho_gate", "line_alpha_gate_deg", "line_end_margin"})
    EXPECT_TRUE(ini.keyExists("smoother_oracle", key)) << key;
}

TEST(SmoothOptions, UnknownKeysAndOutOfRangeValuesAreErrors)
{
  SmootherOptions options;
  EXPECT_THROW(options.loadFromConfigFile(mrpt::config::CConfigFileMemory("[smoother]\nlos = huber\n"),
                                          "smoother"),
               ConfigError);
  EXPECT_THROW(options.loadFromConfigFile(mrpt::config::CConfigFileMemory("[smoother]\nloss = l2\n"),
                                          "smoother"),
               ConfigError);
  EXPECT_THROW(options.loadFromConfigFile(
                   mrpt::config::CConfigFileMemory("[smoother]\nmax_iterations = 0\n"), "smoother"),
               ConfigError);
  options.loadFromConfigFile(
      mrpt::config::CConfigFileMemory("[smoother]\nloss = cauchy\nloss_scale = 3\n"), "smoother");
  EXPECT_EQ(options.loss, "cauchy");
  EXPECT_DOUBLE_EQ(options.lossScale, 3.0);
}

TEST(SmoothOptions, SavedOptionsLoadBackEqual)
{
  SmootherOptions options;
  options.loss = "cauchy";
  options.maxIterations = 42;
  options.linearSolver = "dense_schur";
  options.landmarkCovariance = false;
  mrpt::config::CConfigFileMemory ini;
  options.saveToConfigFile(ini, "smoother");
  SmootherOptions back;
  back.loadFromConfigFile(ini, "smoother");
  EXPECT_EQ(back.loss, "cauchy");
  EXPECT_EQ(back.maxIterations, 42);
  EXPECT_EQ(back.linearSolver, "dense_schur");
  EXPECT_FALSE(back.landmarkCovariance);
}

// The slam stage owns [odometry_noise]: the smoother reads its five keys and leaves the others.
TEST(SmoothOptions, OdometryNoiseReadsItsKeysAndToleratesTheSlamStagesOthers)
{
  OdometryNoiseModel model;
  model.loadFromConfigFile(mrpt::config::CConfigFileMemory(
                               "[odometry_noise]\nsigma_xy_per_m = 0.05\nsigma_theta_min = 0.001\n"
                               "some_slam_only_key = 3\n"),
                           "odometry_noise");
  EXPECT_DOUBLE_EQ(model.sigmaXyPerM, 0.05);
  EXPECT_DOUBLE_EQ(model.sigmaThetaMin, 0.001);
  EXPECT_THROW(model.loadFromConfigFile(
                   mrpt::config::CConfigFileMemory("[odometry_noise]\nsigma_xy_per_m = -1\n"),
                   "odometry_noise"),
               ConfigError);
}

// An increment of 2 m and 90 degrees with 0.05 m/m, 0.1 rad/rad and 0.01 rad/m:
// sigma_xy = 0.1 m, sigma_theta = 0.1 * pi/2 + 0.02 = 0.17708 rad; a 0 m, 0 rad increment gets
// the floors.
TEST(SmoothOptions, OdometryCovarianceGrowsWithDistanceAndTurn)
{
  OdometryNoiseModel model;
  model.sigmaXyPerM = 0.05;
  model.sigmaThetaPerRad = 0.1;
  model.sigmaThetaPerM = 0.01;
  const Eigen::Matrix3d c = model.covariance({2.0, 0.0, kPi / 2});
  EXPECT_NEAR(c(0, 0), 0.01, 1e-12);
  EXPECT_NEAR(c(1, 1), 0.01, 1e-12);
  EXPECT_NEAR(std::sqrt(c(2, 2)), 0.1 * kPi / 2 + 0.02, 1e-12);
  EXPECT_DOUBLE_EQ(c(0, 1), 0.0);
  const Eigen::Matrix3d still = model.covariance({0, 0, 0});
  EXPECT_DOUBLE_EQ(still(0, 0), model.sigmaXyMin * model.sigmaXyMin);
  EXPECT_DOUBLE_EQ(still(2, 2), model.sigmaThetaMin * model.sigmaThetaMin);
}
