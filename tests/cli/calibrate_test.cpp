// sonarslam calibrate as a user runs it: on a simulated log against its truth, on a log through
// the smoother's trajectory, and the errors a wrong reference gets.

#include "cli_runner.h"

#include <sonarslam/core/range_noise.h>

#include <gtest/gtest.h>
#include <mrpt/config/CConfigFile.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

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
  // its truth as a linear model (sigma_xy_per_m 0.003, sigma_theta_per_rad 0.005,
  // sigma_theta_per_m 0.015), the form --growth linear fits (the default is a walk); the
  // scenario's wheelbase is 0.5 % longer than the odometry assumes, so the odometry turns
  // 1.005x too far: turn scale error 1 / 1.005 - 1 = -0.0050.
  const auto dir = freshFolder("calibrate_home_like");
  const auto run = runSonarslam("calibrate --rawlog " + sourcePath("datasets/home_like.rawlog") +
                                " --growth linear --out " + dir + "/noise.ini");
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

TEST(CliCalibrate, FitsHomeLikesWheelSlipAsARandomWalk)
{
  // The simulator's wheel slip is a random walk (src/sim/odometry_model.cpp): each wheel's
  // reading errs by k sqrt(|its travel|), home_like's k = wheel_noise = 0.0005 on a nominal
  // wheelbase b = 0.4 m (true 0.402 m). Driving d straight, the distance errs by k sqrt(d / 2)
  // and the heading by k sqrt(2 d) / b; the model's one position sigma serves x and y, and the
  // lateral error is nil (a heading error of 2e-4 rad over half of a 1.5 cm step), so
  // sigma_xy_per_m^2 = (k^2 / 2) / 2: k / 2 = 2.5e-4, and sigma_theta_per_m = k sqrt(2) / b =
  // 1.77e-3. Turning a in place, each wheel travels a 0.402 / 2: the heading errs by
  // k sqrt(0.402 a) / b, sigma_theta_per_rad = 7.93e-4, and the position by half of
  // k sqrt(0.402 a) along the heading, sigma_xy_per_rad = k sqrt(0.402) / (2 sqrt(2)) =
  // 1.12e-4. The fit starts from default.ini's linear sigmas converted at the log's 1.5 cm
  // steps (0.00037, ...). Bounds 10 %: about 3000 straight and 1500 turning increments give
  // relative standard errors of 1-2 %, and the isotropic position sigma is a model's
  // approximation.
  const auto dir = freshFolder("calibrate_home_like_walk");
  const auto run = runSonarslam("calibrate --rawlog " + sourcePath("datasets/home_like.rawlog") +
                                " --growth random_walk --out " + dir + "/noise.ini");
  ASSERT_EQ(run.exitCode, 0) << run.output;
  EXPECT_NEAR(valueIn(dir + "/noise.ini", "sigma_xy_per_m"), 2.5e-4, 2.5e-5) << run.output;
  EXPECT_NEAR(valueIn(dir + "/noise.ini", "sigma_theta_per_m"), 1.77e-3, 1.77e-4) << run.output;
  EXPECT_NEAR(valueIn(dir + "/noise.ini", "sigma_theta_per_rad"), 7.93e-4, 7.93e-5) << run.output;
  EXPECT_NEAR(valueIn(dir + "/noise.ini", "sigma_xy_per_rad"), 1.12e-4, 1.12e-5) << run.output;
  mrpt::config::CConfigFile file(dir + "/noise.ini");
  EXPECT_EQ(file.read_string("odometry_noise", "growth", ""), "random_walk");
  // And the fitted walk explains the increments' errors: a normalised increment error of 3.00,
  // a consistent model's 3.
  EXPECT_NE(run.output.find("fitted 3.00"), std::string::npos) << run.output;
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

TEST(CliCalibrate, ALogWithoutTruthIsCalibratedOnTheSmoothersResiduals)
{
  // --reference smoother uses no ground truth: the smoother over `sonarslam slam`'s output,
  // its residuals weighed by their redundancy. poles' wheelbase is 0.45 % longer than the
  // odometry assumes: turn scale error 1 / 1.0045 - 1 = -0.0045 (the truth fit: -0.0042). Its
  // sonar reads with sigma sqrt(0.002^2 + (0.005 d)^2) (the scenario's range_noise_floor and
  // _fraction): 5.4 mm at 1 m, 10.2 mm at 2 m, which the fit must give within 15 %, from a
  // prior twice as large (range_std_m 0.004, range_std_fraction 0.01: 10.8 and 20.4 mm; the
  // defaults are the simulator's, so a fit that kept them would pass unseen). The odometry
  // increments of 1.4 cm are far below what the sonar resolves: most odometry sigmas have too
  // few degrees of freedom left and are kept, said so.
  const auto dir = freshFolder("calibrate_smoother");
  const auto poles = sourcePath("datasets/poles.rawlog");
  ASSERT_EQ(runSonarslam("slam --rawlog " + poles + " --out " + dir + "/run").exitCode, 0);
  std::string prior;
  {
    std::ifstream in(sourcePath("config/default.ini"));
    prior.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    const auto replaceAll = [&](const std::string& from, const std::string& to) {
      std::size_t count = 0;
      for (std::size_t at = prior.find(from); at != std::string::npos; at = prior.find(from, at + to.size()), ++count)
        prior.replace(at, from.size(), to);
      return count;
    };
    ASSERT_EQ(replaceAll("\nrange_std_m = 0.002\n", "\nrange_std_m = 0.004\n"), 2u);
    ASSERT_EQ(replaceAll("\nrange_std_fraction = 0.005\n", "\nrange_std_fraction = 0.01\n"), 2u);
    std::ofstream(dir + "/prior.ini") << prior;
  }
  // Linear, the prior's form: its zero sigma_xy_per_rad stays zero (a walk would start it at the
  // floor's value).
  const auto run = runSonarslam("calibrate --rawlog " + poles + " --reference smoother --config " + dir +
                                "/prior.ini --slam " + dir + "/run --growth linear --out " + dir + "/noise.ini");
  ASSERT_EQ(run.exitCode, 0) << run.output;
  EXPECT_NE(run.output.find("converged"), std::string::npos) << run.output;
  EXPECT_EQ(run.output.find("NOT converged"), std::string::npos) << run.output;
  // Kept for too few degrees of freedom (not the linear prior's zero sigma_xy_per_rad, which
  // says "0 in the prior").
  EXPECT_NE(run.output.find("effective degrees of freedom, 20 needed)"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("(kept: 0 in the prior)"), std::string::npos) << run.output;
  const std::size_t at = run.output.find("turn scale error ");
  ASSERT_NE(at, std::string::npos) << run.output;
  EXPECT_NEAR(std::stod(run.output.substr(at + 17)), -0.0045, 0.001) << run.output;

  // The reading noise is in the file commented out (the EKF measured overconfident with it):
  // uncommented, the file is a config the filter takes.
  std::ifstream file(dir + "/noise.ini");
  std::string text((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  const auto value = [&](const std::string& key) {
    const std::size_t at = text.find("; " + key + " = ");
    return at == std::string::npos ? -1.0 : std::stod(text.substr(at + key.size() + 5));
  };
  const double a = value("range_std_m"), b = value("range_std_fraction");
  for (const double d : {1.0, 2.0})
    EXPECT_NEAR(sonarslam::rangeSigma(a, b, d), std::hypot(0.002, 0.005 * d), 0.15 * std::hypot(0.002, 0.005 * d))
        << "at " << d << " m: " << run.output;
  std::string uncommented;
  for (std::size_t at = 0; at < text.size();)
  {
    std::size_t end = text.find('\n', at);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(at, end - at);
    if (line.rfind("; [", 0) == 0 || line.rfind("; range_std", 0) == 0) line = line.substr(2);
    uncommented += line + "\n";
    at = end + 1;
  }
  { std::ofstream(dir + "/uncommented.ini") << uncommented; }
  mrpt::config::CConfigFile ini(dir + "/uncommented.ini");
  EXPECT_EQ(ini.read_double("line_detector", "range_std_m", -1.0, true), a);
  EXPECT_EQ(ini.read_double("motion_lines", "range_std_fraction", -1.0, true), b);
  const auto again = runSonarslam("slam --rawlog " + poles + " --config " + dir +
                                  "/uncommented.ini --out " + dir + "/uncommented");
  EXPECT_EQ(again.exitCode, 0) << again.output;
  const auto slam = runSonarslam("slam --rawlog " + poles + " --config " + dir + "/noise.ini --out " +
                                 dir + "/again");
  EXPECT_EQ(slam.exitCode, 0) << slam.output;

  // A config whose filter is observability-constrained stays consistent with the sonar's own
  // noise: the same fit is written uncommented.
  {
    std::string config = prior;
    const std::string key = "\njacobians = first_estimates\n";
    ASSERT_NE(config.find(key), std::string::npos);
    config.replace(config.find(key), key.size(), "\njacobians = observability_constrained\n");
    std::ofstream(dir + "/oc.ini") << config;
  }
  const auto oc = runSonarslam("calibrate --rawlog " + poles + " --reference smoother --config " + dir +
                               "/oc.ini --slam " + dir + "/run --growth linear --out " + dir + "/noise_oc.ini");
  ASSERT_EQ(oc.exitCode, 0) << oc.output;
  mrpt::config::CConfigFile written(dir + "/noise_oc.ini");
  EXPECT_EQ(written.read_double("line_detector", "range_std_m", -1.0, true), a);
  EXPECT_EQ(written.read_double("motion_lines", "range_std_fraction", -1.0, true), b);

  // Without the slam output to smooth, or with it for another reference: the user is told.
  const auto noSlam = runSonarslam("calibrate --rawlog " + poles + " --reference smoother");
  EXPECT_EQ(noSlam.exitCode, 2) << noSlam.output;
  EXPECT_NE(noSlam.output.find("needs --slam DIR"), std::string::npos) << noSlam.output;
  const auto stray = runSonarslam("calibrate --rawlog " + poles + " --slam " + dir + "/run");
  EXPECT_EQ(stray.exitCode, 2) << stray.output;
  EXPECT_NE(stray.output.find("--slam is for --reference smoother"), std::string::npos) << stray.output;
}
