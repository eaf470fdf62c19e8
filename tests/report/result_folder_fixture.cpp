#include <sstream>
#include "result_folder_fixture.h"

#include <sonarslam/results/tum.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace sonarslam::test_support
{
namespace fs = std::filesystem;

std::string freshReportFolder(const std::string& name)
{
  const fs::path folder = fs::path(SONARSLAM_BINARY_DIR) / "test_output" / "report" / name;
  fs::remove_all(folder);
  fs::create_directories(folder);
  return folder.string();
}

void writeFile(const std::string& folder, const std::string& file, const std::string& contents)
{
  std::ofstream out(fs::path(folder) / file);
  if (!out) throw std::runtime_error("cannot write " + file);
  out << contents;
}

namespace
{
/// The loop (0,0) -> (4,0) -> (4,3) -> (0,3) -> (0,0), each side in 2 s, a pose every 0.5 s
/// (17 poses over 8 s); `drift` rotates the path about the origin by drift * t radians and
/// `offset` shifts it diagonally.
std::vector<results::StampedPose> loop(double drift, double offset)
{
  const Point2 corners[] = {{0, 0}, {4, 0}, {4, 3}, {0, 3}, {0, 0}};
  std::vector<results::StampedPose> poses;
  for (int k = 0; k <= 16; ++k)
  {
    const double t = 0.5 * k;
    const int side = std::min(3, static_cast<int>(t / 2));
    const double s = (t - 2 * side) / 2;
    const Point2 a = corners[side], b = corners[side + 1];
    const double x = a.x + s * (b.x - a.x), y = a.y + s * (b.y - a.y);
    const double heading = std::atan2(b.y - a.y, b.x - a.x);
    const double r = drift * t;
    poses.push_back({t, Pose2(std::cos(r) * x - std::sin(r) * y + offset,
                              std::sin(r) * x + std::cos(r) * y + offset, heading + r)});
  }
  return poses;
}
}  // namespace

void writeCompleteResultFolder(const std::string& folder)
{
  results::writeTum(folder + "/ground_truth.tum", loop(0, 0));
  results::writeTum(folder + "/odometry.tum", loop(0.02, 0));
  results::writeTum(folder + "/ekf.tum", loop(0.001, 0.05));
  results::writeTum(folder + "/smoother.tum", loop(0, 0.01));
  writeFile(folder, "map.json", R"({"landmarks":[
    {"id":0,"type":"point","params":[4.5,3.5],"covariance":[[0.01,0.002],[0.002,0.02]],"observations":5},
    {"id":1,"type":"point","params":[-0.5,3.5],"covariance":[[0.02,0],[0,0.01]],"observations":3},
    {"id":2,"type":"line","params":[0.5,-1.5708],"covariance":[[0.001,0],[0,0.0001]],
     "extent":[[0.5,-0.5],[3.5,-0.5]],"observations":9},
    {"id":3,"type":"line","params":[4.5,0.0],"covariance":[[0.001,0],[0,0.0001]],
     "extent":[[4.5,0.5],[4.5,2.5]],"observations":4}]})");
  writeFile(folder, "smoothed_map.json", R"({"landmarks":[
    {"id":0,"type":"point","params":[4.49,3.49],"covariance":[[0.005,0],[0,0.005]],"observations":5},
    {"id":1,"type":"point","params":[-0.49,3.49],"covariance":[[0.005,0],[0,0.005]],"observations":3},
    {"id":2,"type":"line","params":[0.5,-1.5708],"covariance":[[0.0005,0],[0,0.00005]],
     "extent":[[0.5,-0.5],[3.5,-0.5]],"observations":9},
    {"id":3,"type":"line","params":[4.5,0.0],"covariance":[[0.0005,0],[0,0.00005]],
     "extent":[[4.5,0.5],[4.5,2.5]],"observations":4}]})");
  // Point rows: 8 components, one (step 3, nu1 = 0.09 > 0.08) outside. Line rows: both inside.
  writeFile(folder, "innovations.csv",
            "step,time,landmark_id,type,nu0,nu1,bound0,bound1\n"
            "1,0.5,0,point,0.01,-0.02,0.1,0.1\n"
            "2,1.0,0,point,-0.03,0.04,0.08,0.08\n"
            "3,1.5,1,point,0.02,0.09,0.08,0.08\n"
            "4,2.0,1,point,0.0,-0.01,0.06,0.06\n"
            "4,2.0,2,line,0.005,0.01,0.02,0.05\n"
            "5,2.5,3,line,-0.01,-0.02,0.02,0.05\n");
  std::string covariance = "step,time,pxx,pxy,pxt,pyy,pyt,ptt\n";
  for (int k = 0; k <= 16; ++k)
    covariance += std::to_string(k) + "," + std::to_string(0.5 * k) + "," +
                  std::to_string(0.0004 + 0.0001 * k) + ",0,0," +
                  std::to_string(0.0004 + 0.0001 * k) + ",0,0.0001\n";
  writeFile(folder, "ekf_covariance.csv", covariance);
  writeFile(folder, "metrics.json", R"({
    "final_pose_error":{"odometry":{"x_mm":250.5,"y_mm":310.25,"theta_deg":9.125},
                        "ekf":{"x_mm":123.45,"y_mm":67.89,"theta_deg":1.2345}},
    "ate_rmse_m":{"odometry":0.4321,"ekf":0.0456},
    "rpe_per_m":{"odometry":0.0812,"ekf":0.0099},
    "innovation":{"within_2sigma":0.9166},
    "nees":{"mean":2.875,"inside_95":0.93},
    "landmarks":{"points":2,"lines":2},
    "associations":42,
    "timing":{"ms_per_step":1.75},
    "smoother":{"initial_cost":12.5,"final_cost":3.25,"iterations":7,"seconds":0.125},
    "steps":17,
    "config":"[slam]\njcbb_confidence = 0.95\n"})");
  writeFile(folder, "detection.json", R"({"steps":17,
    "point":{"steps_with_feature":9,"count":11,"precision":0.8125,"recall":0.625,"rmse_m":0.0475,
             "on_wall_fraction":0.0625},
    "line":{"steps_with_feature":12,"count":14,"precision":0.9375,"angle_rmse_deg":2.5,
            "offset_rmse_m":0.0325,"endpoint_error_m":0.15}})");
  writeFile(folder, "features.csv",
            "step,time,type,robot_x,robot_y,world_x,world_y,world_end_a_x,world_end_a_y,world_end_b_x,"
            "world_end_b_y\n"
            "1,0.5,point,4.0,3.5,4.5,3.5,,,,\n"
            "2,1.0,point,3.5,3.5,4.45,3.55,,,,\n"
            "3,1.5,line,1.0,-0.5,,,1.0,-0.5,3.0,-0.5\n"
            "4,2.0,point,1.0,1.0,-0.5,3.5,,,,\n");
}

report::TrueWorld roomWorld()
{
  report::TrueWorld world;
  const Point2 corners[] = {{-0.5, -0.5}, {4.5, -0.5}, {4.5, 3.5}, {-0.5, 3.5}};
  for (int i = 0; i < 4; ++i)
  {
    world.walls.push_back({corners[i], corners[(i + 1) % 4]});
    world.reflectors.push_back(corners[i]);
  }
  return world;
}

std::string readText(const std::string& path)
{
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

bool contains(const std::string& text, const std::string& part)
{
  return text.find(part) != std::string::npos;
}

}  // namespace sonarslam::test_support
