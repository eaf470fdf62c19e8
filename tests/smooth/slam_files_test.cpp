// The files the smoother reads from and writes to the slam output folder.
#include <gtest/gtest.h>
#include <sonarslam/results/records.h>
#include <sonarslam/results/slam_csv.h>
#include <sonarslam/results/map_json.h>
#include <sonarslam/results/metrics.h>
#include <sonarslam/smooth/line_geometry.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

using namespace sonarslam;
using namespace sonarslam::smooth;
namespace fs = std::filesystem;

namespace
{
fs::path scratch(const std::string& name)
{
  const fs::path dir = fs::path(SONARSLAM_BINARY_DIR) / "smooth_test_files";
  fs::create_directories(dir);
  return dir / name;
}

void writeText(const fs::path& path, const std::string& text)
{
  std::ofstream(path) << text;
}

nlohmann::json readJson(const fs::path& path)
{
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

template <typename F>
std::string errorOf(F&& f)
{
  try
  {
    f();
  }
  catch (const std::exception& e)
  {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(SmoothSlamFiles, MetricsMergeKeepsOtherKeysAndMergesNestedObjects)
{
  const fs::path path = scratch("metrics.json");
  writeText(path, R"({"ate_rmse_m":{"ekf":0.12,"odometry":0.5},"steps":565})");
  results::mergeIntoMetricsJson(path, {{"ate_rmse_m", {{"smoother", 0.05}}}, {"smoother", {{"iterations", 7}}}});
  const nlohmann::json merged = readJson(path);
  EXPECT_DOUBLE_EQ(merged["ate_rmse_m"]["ekf"].get<double>(), 0.12);
  EXPECT_DOUBLE_EQ(merged["ate_rmse_m"]["odometry"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(merged["ate_rmse_m"]["smoother"].get<double>(), 0.05);
  EXPECT_EQ(merged["steps"].get<int>(), 565);
  EXPECT_EQ(merged["smoother"]["iterations"].get<int>(), 7);
}

TEST(SmoothSlamFiles, MetricsMergeCreatesAMissingFileAndRefusesACorruptOne)
{
  const fs::path fresh = scratch("fresh_metrics.json");
  fs::remove(fresh);
  results::mergeIntoMetricsJson(fresh, {{"a", 1}});
  EXPECT_EQ(readJson(fresh)["a"].get<int>(), 1);

  const fs::path corrupt = scratch("corrupt_metrics.json");
  writeText(corrupt, "{\"ekf\": ");
  EXPECT_NE(errorOf([&] { results::mergeIntoMetricsJson(corrupt, {{"a", 1}}); }).find("corrupt_metrics.json"),
            std::string::npos);
  std::ifstream in(corrupt);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), "{\"ekf\": ") << "left untouched";
}

TEST(SmoothSlamFiles, LandmarkMapRoundTrips)
{
  results::Landmark point;
  point.id = 3;
  point.params = {1.5, -2.25};
  point.covariance << 0.01, 0.002, 0.002, 0.03;
  point.observations = 12;
  results::Landmark line;
  line.id = 4;
  line.type = results::LandmarkType::Line;
  line.params = {2.0, 1.25};
  line.covariance << 0.0004, -0.0001, -0.0001, 0.002;
  line.extent = std::array<Point2, 2>{Point2{0, 1}, Point2{2, 3}};
  line.observations = 5;
  const fs::path path = scratch("map.json");
  results::writeMapJson(path, {point, line});
  const auto back = results::readMapJson(path);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].id, 3);
  EXPECT_EQ(back[0].type, results::LandmarkType::Point);
  EXPECT_EQ(back[0].params, point.params);
  EXPECT_EQ(back[0].covariance, point.covariance);
  EXPECT_FALSE(back[0].extent.has_value());
  EXPECT_EQ(back[1].type, results::LandmarkType::Line);
  ASSERT_TRUE(back[1].extent.has_value());
  EXPECT_DOUBLE_EQ((*back[1].extent)[1].y, 3.0);
  EXPECT_EQ(back[1].observations, 5);
}

TEST(SmoothSlamFiles, MalformedMapNamesFileAndEntry)
{
  const fs::path path = scratch("bad_map.json");
  writeText(path, R"({"format":"sonarslam-map","version":1,"landmarks":[{"id":1,"type":"point","params":[0,0],"covariance":[[1,0],[0,1]]},
                                    {"id":2,"type":"curve","params":[0,0],"covariance":[[1,0],[0,1]]}]})");
  const std::string message = errorOf([&] { results::readMapJson(path); });
  EXPECT_NE(message.find("bad_map.json"), std::string::npos) << message;
  EXPECT_NE(message.find("landmarks[1]"), std::string::npos) << message;

  writeText(path, R"({"format":"sonarslam-map","version":1,"landmarks":[{"id":1,"type":"point","params":[0],"covariance":[[1,0],[0,1]]}]})");
  EXPECT_NE(errorOf([&] { results::readMapJson(path); }).find("params"), std::string::npos);
  EXPECT_NE(errorOf([&] { results::readMapJson(scratch("no_such_map.json")); }).find("cannot open"),
            std::string::npos);
}

TEST(SmoothSlamFiles, AssociationsRoundTripAndBadRowsNameLineAndColumn)
{
  results::Association a;
  a.step = 17;
  a.time = 1700000000.125;
  a.landmarkId = 4;
  a.type = results::LandmarkType::Line;
  a.measurement = {1.25, -0.5};
  a.covariance << 0.0004, 0.0001, 0.0001, 0.003;
  a.initialised = true;
  const fs::path path = scratch("associations.csv");
  results::writeAssociationsCsv(path, {a});
  const auto back = results::readAssociationsCsv(path);
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].step, 17u);
  EXPECT_DOUBLE_EQ(back[0].time, a.time);
  EXPECT_EQ(back[0].type, results::LandmarkType::Line);
  EXPECT_EQ(back[0].measurement, a.measurement);
  EXPECT_EQ(back[0].covariance, a.covariance);
  EXPECT_TRUE(back[0].initialised);

  const std::string header = "step,time,landmark_id,type,z0,z1,r00,r01,r11,initialised\n";
  writeText(path, header + "0,0.0,1,point,1,2,0.01,0,0.01,0\n1,0.1,1,point,1,x,0.01,0,0.01,0\n");
  std::string message = errorOf([&] { results::readAssociationsCsv(path); });
  EXPECT_NE(message.find(":3:"), std::string::npos) << message;
  EXPECT_NE(message.find("z1"), std::string::npos) << message;

  writeText(path, header + "0,0.0,1,line,-1,2,0.01,0,0.01,0\n");
  EXPECT_NE(errorOf([&] { results::readAssociationsCsv(path); }).find("rho"), std::string::npos);
  writeText(path, header + "0,0.0,1,point,1,2,0.01,0.5,0.01,0\n");
  EXPECT_NE(errorOf([&] { results::readAssociationsCsv(path); }).find("positive definite"), std::string::npos);
  writeText(path, "step,time\n");
  EXPECT_NE(errorOf([&] { results::readAssociationsCsv(path); }).find("header"), std::string::npos);
}
