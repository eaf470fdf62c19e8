// The large-space scenario (issue 12 item 7): association that survives metre-scale drift.

#include "cli_runner.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <fstream>
#include <string>

using namespace sonarslam::test_support;

TEST(CliHall, EkfSurvivesTheDriftOfALargeHall)
{
  // datasets/hall.rawlog (seed 11): 192 m through a 30 m x 18 m hall with pillar rows; the
  // odometry ends 7.8 m and 13.8 degrees off (ATE 1.94 m). Without the local-map match and the
  // duplicate merge (local_match = false, merge_duplicates = false) the EKF is no better than
  // the odometry (ATE 1.78 m, 21 duplicated landmarks); with them (the defaults) it measured
  // 0.43 m, the smoother with the true associations 0.18 m, 4 duplicates.
  // The bounds: the goal of 0.3 x odometry's ATE (measured 0.07 x); the goal's 2 x the
  // smoother's with true associations (measured 1.01 x; the median over seeds 11-20 is above
  // 2 x, docs/ekf-slam.md "Large spaces"); at most 2 duplicated landmarks (measured 0; the goal is none;
  // main had 21). The robot-pose NEES mean (3 dof) below 40: with the point features at their
  // detector covariance, as points, it was 166 on this log (a pillar's feature faces a
  // viewpoint 1.2 m back and, as a point, errs by its radius alike over a pass); with
  // config/pioneer_p3dx.ini's point weight (x16), cylinders seen from 1 m back and walls carried
  // 3 m past their extent it is 10.3 (EKF ATE 0.224 -> 0.142 m); with each pillar updated at
  // most once per 2 m window (point_update_travel_m) 8.1, EKF 0.119 m (0.84 x the oracle's).
  // Session 17, walls heard from their own side and the partition's faces tied as a slab:
  // NEES 5.5, EKF 0.113 m, smoother 0.069 m, oracle 0.061 m (1.85 x). The oracle gained most:
  // with the partition's two faces two walls, its true associations fit a true map.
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
  EXPECT_LT(ekf, 2.0 * oracle);
  EXPECT_LE(duplicates, 2);
  EXPECT_LT(metrics["nees"]["mean"].get<double>(), 40.0);
  // The navigation output pose takes the EKF's decimetre corrections in without a jump:
  // config/pioneer_p3dx.ini absorbs the gap beyond 2 cm over 50 m of travel and resets only at
  // 1 m. Measured: no reset, RPE per metre 1.22 x the odometry's (with the fixed rates of
  // session 14 alone: 2 resets at 0.5 m and 8.2 x, each 0.5 m jump in one of some 170 one-metre
  // segments adding 0.038 m/m to their RMSE). Bound 1.5 x: well below what one reset costs.
  EXPECT_EQ(metrics["output_pose"]["resets"].get<int>(), 0);
  EXPECT_LT(metrics["rpe_per_m"]["output"].get<double>(),
            1.5 * metrics["rpe_per_m"]["odometry"].get<double>());
}

TEST(CliHall, CylinderRadiiFittedPerPassSurviveTheDrift)
{
  // The same log with the smoother's radii estimated too (config/pioneer_p3dx.ini holds them at
  // the filter's). A pillar's sightings are placed with the pose estimates of their time;
  // between two passes the robot drifts by decimetres, so a radius fitted to every sighting
  // takes the drift for radius: with cylinder_fit_travel_m = 0 the fitted radii reached 0.43 m
  // for pillars of 0.1 m and the EKF ended at 1.24 m ATE (0.64 x odometry's). Fitted to the
  // sightings of the last 5 m of travel (one pass, the default) the largest radius is 0.13 m.
  // Bounds: the 0.3 x odometry's ATE, and no radius above 0.2 m (twice the pillars').
  const std::string dir = freshFolder("hall_cylinders");
  const std::string config = dir + "/cylinders.ini";
  {
    std::ifstream pioneer(sourcePath("config/pioneer_p3dx.ini"));
    std::ofstream out(config);
    int edited = 0;
    for (std::string line; std::getline(pioneer, line);)
    {
      edited += line == "point_model = cylinder";  // the filter's cylinders, as committed
      if (line == "radius_prior_std_m = 0") line = "radius_prior_std_m = 0.1", ++edited;
      out << line << '\n';
    }
    ASSERT_EQ(edited, 2) << "config/pioneer_p3dx.ini no longer has the lines this test edits";
  }
  const auto result = runSonarslam("run " + sourcePath("datasets/hall.rawlog") + " --config " + config +
                                   " --out " + dir + "/run");
  ASSERT_EQ(result.exitCode, 0) << result.output;
  std::ifstream in(dir + "/run/metrics.json");
  const auto metrics = nlohmann::json::parse(in);
  EXPECT_LT(metrics["ate_rmse_m"]["ekf"].get<double>(), 0.3 * metrics["ate_rmse_m"]["odometry"].get<double>());
  std::ifstream mapFile(dir + "/run/map.json");
  const auto map = nlohmann::json::parse(mapFile);
  double largest = 0;
  int points = 0;
  for (const auto& l : map["landmarks"])
    if (l["type"] == "point") ++points, largest = std::max(largest, l.value("radius", 0.0));
  ASSERT_GT(points, 10);  // the pillars are mapped (else the radius bound proves nothing)
  ASSERT_GT(largest, 0.05);  // radii are fitted: the cylinder model is on (points all have 0)
  EXPECT_LT(largest, 0.2);
}
