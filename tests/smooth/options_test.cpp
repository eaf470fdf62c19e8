#include <gtest/gtest.h>
#include <mrpt/config/CConfigFile.h>
#include <mrpt/config/CConfigFileMemory.h>
#include <sonarslam/core/angle.h>
#include <sonarslam/core/option_reader.h>
#include <sonarslam/smooth/oracle_association.h>
#include <sonarslam/smooth/slam_folder.h>
#include <sonarslam/smooth/smoother_options.h>

#include <fstream>

using namespace sonarslam;
using namespace sonarslam::smooth;

// The defaults in code must be the values of config/default.ini's smooth block.
TEST(SmoothOptions, DefaultsEqualTheDefaultIni)
{
  const mrpt::config::CConfigFile ini(std::string(SONARSLAM_SOURCE_DIR) + "/config/default.ini");
  const SmootherOptions code;
  SmootherOptions file;
  file.loss = RobustLoss::Cauchy;  // not the default: a key missing from the file shows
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
  EXPECT_EQ(file.causalEverySteps, code.causalEverySteps);
  for (const char* key : {"loss", "loss_scale", "max_iterations", "function_tolerance",
                          "gradient_tolerance", "parameter_tolerance", "linear_solver", "threads",
                          "landmark_covariance", "causal_every_steps"})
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
  EXPECT_THROW(options.loadFromConfigFile(
                   mrpt::config::CConfigFileMemory("[smoother]\ncausal_every_steps = -1\n"), "smoother"),
               ConfigError);
  options.loadFromConfigFile(
      mrpt::config::CConfigFileMemory("[smoother]\nloss = cauchy\nloss_scale = 3\n"), "smoother");
  EXPECT_EQ(options.loss, RobustLoss::Cauchy);
  EXPECT_DOUBLE_EQ(options.lossScale, 3.0);
}

TEST(SmoothOptions, SavedOptionsLoadBackEqual)
{
  SmootherOptions options;
  options.loss = RobustLoss::Cauchy;
  options.maxIterations = 42;
  options.linearSolver = LinearSolver::DenseSchur;
  options.landmarkCovariance = false;
  options.causalEverySteps = 25;
  mrpt::config::CConfigFileMemory ini;
  options.saveToConfigFile(ini, "smoother");
  SmootherOptions back;
  back.loadFromConfigFile(ini, "smoother");
  EXPECT_EQ(back.loss, RobustLoss::Cauchy);
  EXPECT_EQ(back.maxIterations, 42);
  EXPECT_EQ(back.linearSolver, LinearSolver::DenseSchur);
  EXPECT_FALSE(back.landmarkCovariance);
  EXPECT_EQ(back.causalEverySteps, 25);
}

// The cylinder view lag is one model of the TBF feature: the smoother takes the filter's
// [slam] value, and a [smoother] key of its own would be a second definition.
TEST(SmoothOptions, TheViewLagIsTheFiltersSlamKey)
{
  const std::string dir = ::testing::TempDir();
  const std::string path = dir + "view_lag.ini";
  std::ofstream(path) << "[slam]\ncylinder_view_lag_m = 0.3\n";
  EXPECT_DOUBLE_EQ(loadSmoothFolderOptions(path, dir).smoother.cylinderViewLagM, 0.3);

  std::ofstream(path) << "[smoother]\ncylinder_view_lag_m = 0.3\n";
  try
  {
    loadSmoothFolderOptions(path, dir);
    FAIL() << "[smoother] cylinder_view_lag_m was accepted";
  }
  catch (const SlamFolderError& e)
  {
    EXPECT_NE(std::string(e.what()).find("[slam] cylinder_view_lag_m"), std::string::npos)
        << e.what();
  }
}
