// A short simulated run through the whole chain: simulator -> detectors -> EKF-SLAM.

#include <sonarslam/core/angle.h>
#include <sonarslam/detect/feature_detector.h>
#include <sonarslam/sim/scenario.h>
#include <sonarslam/sim/simulate.h>
#include <sonarslam/slam/slam_options.h>
#include <sonarslam/slam/slam_run.h>

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <regex>
#include <sstream>

using namespace sonarslam;

namespace
{
// home_like cut to two laps (the rectangle twice, about 1800 steps and 20 m).
std::vector<Step> firstTwoLapsOfHomeLike(std::uint64_t seed)
{
  const std::string path = std::string(SONARSLAM_SOURCE_DIR) + "/datasets/scenarios/home_like.ini";
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  const std::string twoLaps = std::regex_replace(text.str(), std::regex("\nlaps = [0-9]+"), "\nlaps = 2");
  const sim::Scenario scenario = sim::Scenario::fromText(twoLaps, path + " (two laps)");
  return sim::simulate(scenario, seed);
}

double positionError(const Pose2& a, const Pose2& b) { return std::hypot(a.x - b.x, a.y - b.y); }
}  // namespace

TEST(SlamScenarioRun, TwoLapsOfHomeLikeEndCloseToTheTruth)
{
  const std::vector<Step> steps = firstTwoLapsOfHomeLike(3);
  ASSERT_GT(steps.size(), 1600u);
  detect::FeatureDetector detector(detect::DetectorOptions{});
  slam::SlamRun run(slam::SlamOptions{}, slam::OdometryNoiseModel{});
  for (const Step& s : steps) run.process(detector.process(s));

  const Pose2 truth = *steps.back().truth;
  const Pose2 ekf = run.trajectory().back().pose;
  const double odometryError = positionError(steps.back().odometry, truth);
  const double ekfError = positionError(ekf, truth);
  RecordProperty("odometry_error_mm", int(1000 * odometryError));
  RecordProperty("ekf_error_mm", int(1000 * ekfError));
  RecordProperty("odometry_heading_error_mdeg", int(1000 * radToDeg(std::abs(angleDifference(steps.back().odometry.phi, truth.phi)))));
  RecordProperty("ekf_heading_error_mdeg", int(1000 * radToDeg(std::abs(angleDifference(ekf.phi, truth.phi)))));
  // Two laps are two fifths of the paper's run; its Table I EKF error after five laps is
  // 36 mm in position and 0.5 deg. Odometry alone ends about 90 mm and 3 deg off here (the
  // 0.5% wheelbase error), so the bounds of 50 mm and 1 degree fail without the filter's
  // corrections and leave room for the map of two laps being less refined than of five.
  EXPECT_GT(odometryError, 0.06);  // the scenario still drifts as designed (else the bound below proves nothing)
  EXPECT_LT(ekfError, 0.05) << "odometry error " << odometryError;
  EXPECT_LT(std::abs(angleDifference(ekf.phi, truth.phi)), degToRad(1.0));
  // The map of one room: walls and furniture faces (lines), table legs and corners (points);
  // a few of each at least, and no explosion of duplicates (the room has 4 walls, 6 furniture
  // pieces and 5 poles, about 40 reflectors).
  std::size_t points = 0, lines = 0;
  for (const auto& l : run.map()) (l.type == results::LandmarkType::Point ? points : lines)++;
  EXPECT_GE(points, 3u);
  EXPECT_GE(lines, 3u);
  EXPECT_LT(points + lines, 60u);
  // The scenario's robot has a wheelbase 1.005 times the nominal one, so a reported turn is
  // 1/1.005 of the true one: the turn-scale error the filter learns (d_true = d (1 + s)) should
  // be s = 1/1.005 - 1 = -0.004975, within three of its own standard deviations.
  const double trueScaleError = 1.0 / 1.005 - 1.0;
  EXPECT_NEAR(run.turnScaleError(), trueScaleError, 3.0 * run.turnScaleErrorSigma())
      << "sigma " << run.turnScaleErrorSigma();
  EXPECT_LT(run.turnScaleErrorSigma(), 0.002);  // two laps of turning pin it down
}
