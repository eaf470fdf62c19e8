// The exported bearing-range rawlog runs through MRPT's stock EKF-SLAM app (kf-slam with
// CRangeBearingKFSLAM2D) and gives a sensible map.
#include <gtest/gtest.h>
#include <sonarslam/detect/bearing_range_export.h>
#include <sonarslam/detect/feature_detector.h>
#include <sonarslam/sim/scenario.h>
#include <sonarslam/sim/simulate.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

using namespace sonarslam;

namespace
{
const char* kKfSlam = "/usr/bin/kf-slam";

/// kf-slam's options: 2D range-bearing EKF-SLAM, no window, no periodic logs.
/// (SAVE_LOG_FREQUENCY must not be 0: kf-slam takes the step number modulo it.)
std::string kfSlamIni(const std::string& logDir)
{
  return "[MappingApplication]\n"
         "kf_implementation = CRangeBearingKFSLAM2D\n"
         "ground_truth_file =\n"
         "ground_truth_file_robot =\n"
         "logOutput_dir = " + logDir + "\n"
         "SAVE_LOG_FREQUENCY = 1000000\n"
         "SHOW_3D_LIVE = false\n"
         "CAMERA_3DSCENE_FOLLOWS_ROBOT = false\n"
         "[RangeBearingKFSLAM_KalmanFilter]\n"
         "method = 0\n"
         "verbose = 0\n"
         "[RangeBearingKFSLAM]\n"
         "stdXY_no_odo = 0.1\n"
         "stdPhi_no_odo_deg = 2\n"
         "std_odo_z_additional = 0\n"
         "force_ignore_odometry = false\n"
         "std_sensor_range = 0.05\n"
         "std_sensor_yaw_deg = 3\n"
         "std_sensor_pitch_deg = 0.1\n"
         "quantiles_3D_representation = 3\n";
}
}  // namespace

TEST(DetectKfSlamInterop, StockKfSlamProcessesTheExportedPointFeatures)
{
  if (!std::filesystem::exists(kKfSlam)) GTEST_SKIP() << kKfSlam << " is not installed";
  const auto scenario =
      sim::Scenario::fromFile(std::string(SONARSLAM_SOURCE_DIR) + "/datasets/scenarios/poles.ini");
  const auto steps = sim::simulate(scenario, scenario.defaultSeed());
  const auto features = detect::detectRun(steps, detect::DetectorOptions{});

  const std::filesystem::path dir =
      std::filesystem::path(SONARSLAM_BINARY_DIR) / "test_output" / "detect_kf_slam";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string rawlog = (dir / "points.rawlog").string();
  detect::writeBearingRangeRawlog(rawlog, steps, features);
  std::ofstream((dir / "kf.ini").string()) << kfSlamIni((dir / "log").string());

  const std::string output = (dir / "kf.out").string();
  const std::string command = std::string(kKfSlam) + " " + (dir / "kf.ini").string() + " " +
                              rawlog + " > " + output + " 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << "kf-slam failed, see " << output;

  std::stringstream log;
  log << std::ifstream(output).rdbuf();
  const std::string text = log.str();
  EXPECT_NE(text.find("KF-SLAM finished"), std::string::npos) << output;
  // One kf-slam step per action/sensory-frame pair: every step of the run was processed.
  EXPECT_NE(text.find("Step " + std::to_string(steps.size() - 1) + " "), std::string::npos);
  // The map: the default detector finds 6 of the 7 poles and nothing else (precision 1.0,
  // see scenario_figures_test.cpp). A wrong bearing convention (mirrored yaw, wrong frame)
  // would make re-observations incompatible and start a landmark for most of the 540
  // observations; so between 1 and 12 landmarks means the observations were understood.
  const std::regex landmarkLine("# of landmarks in the map: ([0-9]+)");
  std::string lastCount;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), landmarkLine);
       it != std::sregex_iterator(); ++it)
    lastCount = (*it)[1];
  ASSERT_FALSE(lastCount.empty()) << output;
  const int landmarks = std::stoi(lastCount);
  EXPECT_GE(landmarks, 1);
  EXPECT_LE(landmarks, 12);
}
