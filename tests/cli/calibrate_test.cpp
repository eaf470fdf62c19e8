// sonarslam calibrate as a user runs it: on a simulated log against its truth, on a log through
// the smoother's trajectory, and the errors a wrong reference gets.

#include "cli_runner.h"

#include <gtest/gtest.h>
#include <mrpt/config/CConfigFile.h>

#include <filesystem>

using namespace sonarslam::test_support;

namespace
{
double valueIn(const std::string& ini, const std::string& key)
{
  mrpt::config::CConfigFile file(ini);
  return file.read_double("odometry_noise", key, -1.0, true);
}
}  // namespace

TEST(CliCalibrate, RecoversHomeLikesOdometryAgainstItsTruth)
{
  // config/default.ini's [odometry_noise] was measured by hand on simulated home_like against
  // its truth (sigma_xy_per_m 0.003, sigma_theta_per_rad 0.005, sigma_theta_per_m 0.015); the
  // scenario's wheelbase is 0.5 % longer than the odometry assumes, so the odometry turns
  // 1.005x too far: turn scale error 1 / 1.005 - 1 = -0.0050.
  const auto dir = freshFolder("calibrate_home_like");
  const auto run = runSonarslam("calibrate --rawlog " + sourcePath("datasets/home_like.rawlog") +
                                " --out " + dir + "/noise.ini");
  ASSERT_EQ(run.exitCode, 0) << run.output;
  EXPECT_NEAR(valueIn(dir + "/noise.ini", "sigma_xy_per_m"), 0.003, 0.0015) << run.output;
  EXPECT_NEAR(valueIn(dir + "/noise.ini", "sigma_theta_per_rad"), 0.005, 0.0015) << run.output;
  EXPECT_NEAR(valueIn(dir + "/noise.ini", "sigma_theta_per_m"), 0.015, 0.004) << run.output;
  EXPECT_NE(run.output.find("turn scale error -0.005"), std::string::npos) << run.output;
  // The section is one the EKF takes as it is.
  const auto slam = runSonarslam("slam --rawlog " + sourcePath("datasets/poles.rawlog") +
                                 " --config " + dir + "/noise.ini --out " + dir + "/slam");
  EXPECT_EQ(slam.exitCode, 0) << slam.output;
}

TEST(CliCalibrate, ATrajectoryFileServesAsTheReference)
{
  // The truth as a TUM file is the same reference as --reference truth: the same fit, to the
  // printed digit (a log without truth gives its motion-capture trajectory this way).
  const auto dir = freshFolder("calibrate_poles");
  const auto poles = sourcePath("datasets/poles.rawlog");
  ASSERT_EQ(runSonarslam("slam --rawlog " + poles + " --out " + dir + "/run").exitCode, 0);
  const auto truth = runSonarslam("calibrate --rawlog " + poles);
  const auto file = runSonarslam("calibrate --rawlog " + poles + " --reference " + dir +
                                 "/run/ground_truth.tum");
  ASSERT_EQ(truth.exitCode, 0) << truth.output;
  ASSERT_EQ(file.exitCode, 0) << file.output;
  const auto table = [](const std::string& output) { return output.substr(0, output.find("\n;")); };
  EXPECT_EQ(table(truth.output), table(file.output));
}

TEST(CliCalibrate, AReferenceOfAnotherLogOrNoTruthIsAClearError)
{
  const auto dir = freshFolder("calibrate_errors");
  ASSERT_EQ(runSonarslam("slam --rawlog " + sourcePath("datasets/poles.rawlog") + " --out " + dir + "/run")
                .exitCode,
            0);
  // poles' trajectory is not home_like's: the first step of home_like has no pose there.
  const auto other = runSonarslam("calibrate --rawlog " + sourcePath("datasets/home_like.rawlog") +
                                  " --reference " + dir + "/run/ekf.tum --out " + dir + "/x.ini");
  EXPECT_EQ(other.exitCode, 2) << other.output;
  EXPECT_NE(other.output.find("has no pose at the time of step 0"), std::string::npos)
      << other.output;
  EXPECT_FALSE(std::filesystem::exists(dir + "/x.ini"));

  const std::string realLog = std::string(SONARSLAM_SHARED_DIR) + "/datasets/real/udacity-robond-8sonar";
  if (!std::filesystem::exists(realLog)) GTEST_SKIP() << "no real log at " << realLog;
  const auto rawlog = dir + "/udacity.rawlog";
  ASSERT_EQ(runSonarslam("import-text --ranges " + realLog + "/measurement.txt --poses " + realLog +
                         "/poses.txt --format " + sourcePath("config/udacity_robond_8sonar.ini") +
                         " --out " + rawlog)
                .exitCode,
            0);
  const auto noTruth = runSonarslam("calibrate --rawlog " + rawlog);
  EXPECT_EQ(noTruth.exitCode, 2) << noTruth.output;
  EXPECT_NE(noTruth.output.find("has no ground truth"), std::string::npos) << noTruth.output;
  EXPECT_NE(noTruth.output.find("--reference"), std::string::npos) << noTruth.output;
}
