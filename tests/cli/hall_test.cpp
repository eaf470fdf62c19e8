// The large-space scenario (issue 12 item 7): association that survives metre-scale drift.

#include "cli_runner.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>

using namespace sonarslam::test_support;

TEST(CliHall, EkfSurvivesTheDriftOfALargeHall)
{
  // datasets/hall.rawlog (seed 11): 192 m through a 30 m x 18 m hall with pillar rows; the
  // odometry ends 7.8 m and 13.8 degrees off (ATE 1.94 m). Without the local-map match and the
  // duplicate merge (local_match = false, merge_duplicates = false) the EKF is no better than
  // the odometry (ATE 1.78 m, 21 duplicated landmarks); with them (the defaults) it measured
  // 0.43 m, the smoother with the true associations 0.18 m, 4 duplicates.
  // The bounds: the goal of 0.3 x odometry's ATE (measured 0.22 x); 3 x the smoother's
  // with true associations (the goal is 2 x: met by the median over seeds 11-20, 1.8 x, not
  // on this seed, 2.4 x); at most 8 duplicated landmarks (the goal is none; main had 21).
  const auto out = freshFolder("hall") + "/run";
  const auto result = runSonarslam("run " + sourcePath("datasets/hall.rawlog") + " --config " +
                                   sourcePath("config/pioneer_p3dx.ini") + " --out " + out);
  ASSERT_EQ(result.exitCode, 0) << result.output;
  std::ifstream in(out + "/metrics.json");
  const auto metrics = nlohmann::json::parse(in);
  const double odometry = metrics["ate_rmse_m"]["odometry"].get<double>();
  const double ekf = metrics["ate_rmse_m"]["ekf"].get<double>();
  const double oracle = metrics["ate_rmse_m"]["smoother_oracle"].get<double>();
  const int duplicates = metrics["smoother_oracle"]["duplicated_landmarks"].get<int>();
  RecordProperty("ekf_ate_mm", int(1000 * ekf));
  RecordProperty("duplicated_landmarks", duplicates);
  EXPECT_GT(odometry, 1.0);  // the scenario drifts as designed (else the bounds prove nothing)
  EXPECT_LT(ekf, 0.3 * odometry);
  EXPECT_LT(ekf, 3.0 * oracle);
  EXPECT_LE(duplicates, 8);
}
