// The readers of the result folder's files: what they accept and how they report bad input.

#include "result_folder_fixture.h"

#include "report/innovation_fraction.h"
#include <sonarslam/report/input_error.h>
#include <sonarslam/report/result_folder.h>
#include <sonarslam/results/landmark.h>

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
  EXPECT_EQ(folder.missing, (std::vector<std::string>{"output.tum", "smoother_oracle.tum"}));
  // odometry, ekf, smoother (the fixture writes no output.tum, no smoother_oracle.tum).
  ASSERT_EQ(folder.trajectories.size(), 3u);
  EXPECT_EQ(folder.trajectories[1].source.key, "ekf");
  EXPECT_EQ(folder.trajectories[1].poses.size(), 17u);
  ASSERT_TRUE(folder.ekfMap);
  ASSERT_EQ(folder.ekfMap->size(), 4u);
  EXPECT_EQ((*folder.ekfMap)[2].type, results::LandmarkType::Line);
  ASSERT_TRUE((*folder.ekfMap)[2].extent);
  EXPECT_DOUBLE_EQ((*(*folder.ekfMap)[2].extent)[1].x, 3.5);
  EXPECT_DOUBLE_EQ((*folder.ekfMap)[0].covariance(0, 1), 0.002);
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
  // 5 trajectories + truth + 2 maps + innovations + covariance + metrics + detection + features.
  EXPECT_EQ(folder.missing.size(), 13u);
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
  writeFile(dir, "map.json", R"({"format":"sonarslam-map","version":1,"landmarks":[
    {"id":0,"type":"point","params":[1,2],"covariance":[[1,0],[0,1]]},
    {"id":1,"type":"plane","params":[1,2],"covariance":[[1,0],[0,1]]}]})");
  const auto message = errorOf([&] { readResultFolder(dir); });
  EXPECT_NE(message.find("map.json"), std::string::npos) << message;
  EXPECT_NE(message.find("landmarks[1]"), std::string::npos) << message;
  EXPECT_NE(message.find("type"), std::string::npos) << message;
}

// The fixture's rows: 8 point components with one outside (|0.09| > 0.08), 4 line components
// all inside: 7/8 for points, 4/4 for lines, 11/12 overall.
TEST(ReportInputs, InnovationFractionsAreHandCounted)
{
  const auto dir = freshReportFolder("inputs_fractions");
  test_support::writeCompleteResultFolder(dir);
  const auto rows = readResultFolder(dir).innovations->rows;
  EXPECT_DOUBLE_EQ(fractionWithinBounds(rows, "point"), 7.0 / 8.0);
  EXPECT_DOUBLE_EQ(fractionWithinBounds(rows, "line"), 1.0);
  EXPECT_DOUBLE_EQ(fractionWithinBounds(rows, ""), 11.0 / 12.0);
  EXPECT_TRUE(std::isnan(fractionWithinBounds({}, "")));
}

// The detections figure's input: the world-frame columns of the rows by their type.
TEST(ReportInputs, WorldFeaturesFollowTheTypeColumn)
{
  const auto dir = freshReportFolder("inputs_features");
  test_support::writeCompleteResultFolder(dir);
  const auto features = readResultFolder(dir).features;
  ASSERT_TRUE(features);
  ASSERT_EQ(features->points.size(), 3u);
  EXPECT_DOUBLE_EQ(features->points[1].x, 4.45);
  ASSERT_EQ(features->lines.size(), 1u);
  EXPECT_DOUBLE_EQ(features->lines[0][1].x, 3.0);
}

// A result file that does not parse stops the report with the reader's message.
TEST(ReportInputs, MalformedInnovationsNameLineAndColumn)
{
  const auto dir = freshReportFolder("inputs_bad_csv");
  writeFile(dir, "innovations.csv",
            "step,time,landmark_id,type,nu0,nu1,bound0,bound1\n"
            "1,0.5,0,point,0.01,-0.02,0.1,0.1\n"
            "2,1.0,0,point,abc,0.04,0.08,0.08\n");
  const auto message = errorOf([&] { readResultFolder(dir); });
  EXPECT_NE(message.find("innovations.csv:3"), std::string::npos) << message;
  EXPECT_NE(message.find("nu0"), std::string::npos) << message;
}
