// The readers of the result folder's files: what they accept and how they report bad input.

#include "result_folder_fixture.h"

#include <sonarslam/report/csv_table.h>
#include <sonarslam/report/detected_features.h>
#include <sonarslam/report/innovations_csv.h>
#include <sonarslam/report/input_error.h>
#include <sonarslam/report/map_json.h>
#include <sonarslam/report/result_folder.h>

#include <gtest/gtest.h>

#include <cmath>

using namespace sonarslam;
using namespace sonarslam::report;
using sonarslam::test_support::freshReportFolder;
using sonarslam::test_support::writeFile;

namespace
{
/// The message of the ReportInputError `read` throws (fails the test when it does not throw).
template <typename Read>
std::string errorOf(Read read)
{
  try
  {
    read();
  }
  catch (const ReportInputError& e)
  {
    return e.what();
  }
  ADD_FAILURE() << "no ReportInputError";
  return {};
}
}  // namespace

TEST(ReportInputs, CompleteFolderIsReadWithNothingMissing)
{
  const auto dir = freshReportFolder("inputs_complete");
  test_support::writeCompleteResultFolder(dir);
  const ResultFolder folder = readResultFolder(dir);
  EXPECT_EQ(folder.missing, std::vector<std::string>{"smoother_oracle.tum"});
  // odometry, ekf, smoother (the fixture writes no smoother_oracle.tum).
  ASSERT_EQ(folder.trajectories.size(), 3u);
  EXPECT_EQ(folder.trajectories[1].source.key, "ekf");
  EXPECT_EQ(folder.trajectories[1].poses.size(), 17u);
  ASSERT_TRUE(folder.ekfMap);
  ASSERT_EQ(folder.ekfMap->size(), 4u);
  EXPECT_EQ((*folder.ekfMap)[2].type, MapLandmark::Type::Line);
  ASSERT_TRUE((*folder.ekfMap)[2].extent);
  EXPECT_DOUBLE_EQ((*(*folder.ekfMap)[2].extent)[1].x, 3.5);
  EXPECT_DOUBLE_EQ((*folder.ekfMap)[0].covariance[0][1], 0.002);
  ASSERT_TRUE(folder.innovations);
  EXPECT_EQ(folder.innovations->rows.size(), 6u);
  EXPECT_TRUE(folder.innovations->nonFiniteLines.empty());
  ASSERT_TRUE(folder.ekfCovariance);
  EXPECT_EQ(folder.ekfCovariance->size(), 17u);
}

TEST(ReportInputs, MissingFilesAreListedNotFatal)
{
  const auto dir = freshReportFolder("inputs_empty");
  const ResultFolder folder = readResultFolder(dir);
  EXPECT_TRUE(folder.trajectories.empty());
  EXPECT_FALSE(folder.ekfMap);
  EXPECT_FALSE(folder.metrics);
  // 4 trajectories + truth + 2 maps + innovations + covariance + metrics + detection + features.
  EXPECT_EQ(folder.missing.size(), 12u);
  EXPECT_TRUE(folder.isMissing("map.json"));
}

TEST(ReportInputs, MissingFolderIsAnError)
{
  const auto message = errorOf([] { readResultFolder("/nonexistent/sonarslam/result"); });
  EXPECT_NE(message.find("/nonexistent/sonarslam/result"), std::string::npos) << message;
}

TEST(ReportInputs, MalformedMapNamesFileAndLandmark)
{
  const auto dir = freshReportFolder("inputs_bad_map");
  writeFile(dir, "map.json", R"({"landmarks":[
    {"id":0,"type":"point","params":[1,2],"covariance":[[1,0],[0,1]]},
    {"id":1,"type":"plane","params":[1,2],"covariance":[[1,0],[0,1]]}]})");
  const auto message = errorOf([&] { readResultFolder(dir); });
  EXPECT_NE(message.find("map.json"), std::string::npos) << message;
  EXPECT_NE(message.find("landmarks[1]"), std::string::npos) << message;
  EXPECT_NE(message.find("type"), std::string::npos) << message;
}

TEST(ReportInputs, MapWithMissingCovarianceOrBrokenJsonIsAnError)
{
  const auto dir = freshReportFolder("inputs_bad_map2");
  writeFile(dir, "a.json", R"({"landmarks":[{"id":0,"type":"point","params":[1,2]}]})");
  EXPECT_NE(errorOf([&] { readMapJson(dir + "/a.json"); }).find("covariance"), std::string::npos);
  writeFile(dir, "b.json", R"({"landmarks":[{"id":0,)");
  EXPECT_NE(errorOf([&] { readMapJson(dir + "/b.json"); }).find("not valid JSON"),
            std::string::npos);
}

TEST(ReportInputs, CsvNonNumberNamesLineAndColumn)
{
  const auto dir = freshReportFolder("inputs_bad_csv");
  writeFile(dir, "innovations.csv",
            "step,time,landmark_id,type,nu0,nu1,bound0,bound1\n"
            "1,0.5,0,point,0.01,-0.02,0.1,0.1\n"
            "2,1.0,0,point,abc,0.04,0.08,0.08\n");
  const auto message = errorOf([&] { readInnovations(dir + "/innovations.csv"); });
  EXPECT_NE(message.find("innovations.csv:3"), std::string::npos) << message;
  EXPECT_NE(message.find("nu0"), std::string::npos) << message;
}

TEST(ReportInputs, CsvMissingColumnAndRaggedRowAreErrors)
{
  const auto dir = freshReportFolder("inputs_bad_csv2");
  writeFile(dir, "c.csv", "step,time,pxx,pxy,pxt,pyy,pyt\n1,0.5,1,0,0,1,0\n");
  EXPECT_NE(errorOf([&] { readPoseCovariances(dir + "/c.csv"); }).find("'ptt'"), std::string::npos);
  writeFile(dir, "d.csv", "a,b\n1,2\n3\n");
  EXPECT_NE(errorOf([&] { CsvTable::read(dir + "/d.csv"); }).find("d.csv:3"), std::string::npos);
}

// The fixture's rows: 8 point components with one outside (|0.09| > 0.08), 4 line components
// all inside: 7/8 for points, 4/4 for lines, 11/12 overall.
TEST(ReportInputs, InnovationFractionsAreHandCounted)
{
  const auto dir = freshReportFolder("inputs_fractions");
  test_support::writeCompleteResultFolder(dir);
  const auto rows = readInnovations(dir + "/innovations.csv").rows;
  EXPECT_DOUBLE_EQ(fractionWithinBounds(rows, "point"), 7.0 / 8.0);
  EXPECT_DOUBLE_EQ(fractionWithinBounds(rows, "line"), 1.0);
  EXPECT_DOUBLE_EQ(fractionWithinBounds(rows, ""), 11.0 / 12.0);
  EXPECT_TRUE(std::isnan(fractionWithinBounds({}, "")));
}

// A NaN bound (sqrt of a negative innovation variance, as a faulty filter writes "-nan") is
// not a reason to refuse the report: the row is set aside and its line reported.
TEST(ReportInputs, NonFiniteInnovationRowsAreSetAsideWithTheirLines)
{
  const auto dir = freshReportFolder("inputs_nan_innovation");
  writeFile(dir, "innovations.csv",
            "step,time,landmark_id,type,nu0,nu1,bound0,bound1\n"
            "1,0.5,0,point,0.01,-0.02,0.1,0.1\n"
            "2,1.0,3,line,0.006,-0.03,-nan,0.33\n"
            "3,1.5,3,line,inf,-0.03,0.1,0.33\n");
  const auto log = readInnovations(dir + "/innovations.csv");
  ASSERT_EQ(log.rows.size(), 1u);
  EXPECT_EQ(log.nonFiniteLines, (std::vector<std::size_t>{3, 4}));
}

TEST(ReportInputs, WorldFeaturesFollowTheTypeColumn)
{
  const auto dir = freshReportFolder("inputs_features");
  test_support::writeCompleteResultFolder(dir);
  const auto features = worldFeatures(CsvTable::read(dir + "/features.csv"));
  EXPECT_TRUE(features.hasWorldColumns);
  ASSERT_EQ(features.points.size(), 3u);
  EXPECT_DOUBLE_EQ(features.points[1].x, 4.45);
  ASSERT_EQ(features.lines.size(), 1u);
  EXPECT_DOUBLE_EQ(features.lines[0][1].x, 3.0);
}

// `sonarslam detect` names the line end points world_end_a_x ... world_end_b_y and leaves the
// point cells of line rows empty (and the line cells of point rows).
TEST(ReportInputs, WorldFeaturesReadTheDetectStagesColumnNames)
{
  const auto dir = freshReportFolder("inputs_features_detect_names");
  writeFile(dir, "features.csv",
            "step,time,type,x,y,world_x,world_y,world_end_a_x,world_end_a_y,world_end_b_x,"
            "world_end_b_y\n"
            "1,0.1,line,,,,,1.5,0.01,2.0,-0.004\n"
            "2,0.2,point,1,2,3.25,4.5,,,,\n");
  const auto features = worldFeatures(CsvTable::read(dir + "/features.csv"));
  ASSERT_EQ(features.lines.size(), 1u);
  EXPECT_DOUBLE_EQ(features.lines[0][0].x, 1.5);
  EXPECT_DOUBLE_EQ(features.lines[0][1].y, -0.004);
  ASSERT_EQ(features.points.size(), 1u);
  EXPECT_DOUBLE_EQ(features.points[0].x, 3.25);
}

TEST(ReportInputs, FeaturesWithoutWorldColumnsHaveNothingToDraw)
{
  const auto dir = freshReportFolder("inputs_features_robot_only");
  writeFile(dir, "features.csv", "step,time,type,robot_x,robot_y\n1,0.5,point,1,2\n");
  const auto features = worldFeatures(CsvTable::read(dir + "/features.csv"));
  EXPECT_FALSE(features.hasWorldColumns);
  EXPECT_TRUE(features.points.empty());
}
