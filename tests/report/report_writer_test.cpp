// The whole report from a hand-made result folder: files, figures, and the text.

#include "result_folder_fixture.h"

#include <sonarslam/report/figure.h>
#include <sonarslam/report/input_error.h>
#include <sonarslam/report/report_document.h>
#include <sonarslam/report/report_writer.h>
#include <sonarslam/report/result_folder.h>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

using namespace sonarslam;
using namespace sonarslam::report;
using sonarslam::test_support::contains;
using sonarslam::test_support::readText;
namespace fs = std::filesystem;

namespace
{

/// Pixels of exactly this colour (B, G, R) in an image.
int pixelsOfColour(const cv::Mat& image, const cv::Vec3b& colour)
{
  int count = 0;
  for (int v = 0; v < image.rows; ++v)
    for (int u = 0; u < image.cols; ++u) count += image.at<cv::Vec3b>(v, u) == colour;
  return count;
}

const char* kFigures[] = {"map.png", "trajectories.png", "innovations.png", "pose_error.png",
                          "detections.png"};

ReportInputs withWorld(const std::string& dir)
{
  ReportInputs inputs;
  inputs.folder = dir;
  inputs.world = test_support::roomWorld();
  return inputs;
}
}  // namespace

TEST(ReportWriter, CompleteFolderGivesEveryFileAndFigureOfTheDocumentedSize)
{
  const auto dir = test_support::freshReportFolder("writer_complete");
  test_support::writeCompleteResultFolder(dir);
  const ReportSummary summary = writeReport(withWorld(dir));
  for (const char* file : {"report.html", "report.md", "scene.3Dscene"})
    EXPECT_TRUE(fs::exists(dir + "/" + file)) << file;
  ASSERT_EQ(summary.figures.size(), 5u);
  for (const auto& outcome : summary.figures)
    EXPECT_TRUE(outcome.figure) << outcome.file << ": " << outcome.omittedBecause;
  for (const char* file : kFigures)
  {
    const cv::Mat image = cv::imread(dir + "/" + file);
    ASSERT_FALSE(image.empty()) << file << " does not decode";
    EXPECT_EQ(image.cols, kFigureWidth) << file;
    EXPECT_EQ(image.rows, kFigureHeight) << file;
  }
  // No temporary files of the atomic writes are left behind: 12 inputs (no oracle trajectory)
  // + 5 figures + scene + 2 documents.
  std::size_t files = 0;
  for (const auto& entry : fs::directory_iterator(dir)) files += entry.is_regular_file();
  EXPECT_EQ(files, 11u + 5u + 1u + 2u);
}

TEST(ReportWriter, HtmlAndMarkdownShowTheMetricsTheyWereGiven)
{
  const auto dir = test_support::freshReportFolder("writer_metrics");
  test_support::writeCompleteResultFolder(dir);
  writeReport(withWorld(dir));
  for (const char* file : {"report.html", "report.md"})
  {
    const std::string text = readText(dir + "/" + file);
    // Table I of this run (metrics.json: x 123.45 mm, y 67.89 mm, theta 1.2345 deg; odometry
    // 250.5, 310.25, 9.125) at 0.1 mm and 0.01 deg (printf rounds the exact binary ties 310.25
    // and 9.125 to even), and the paper's.
    const bool markdown = file == std::string("report.md");
    for (const std::string value : {"123.5", "67.9", "1.23", "250.5", "310.2", "9.12", "218.7",
                                    "283.4", "9.6", "29.6", "21.5"})
    {
      // A whole table cell, so that "123.45" does not pass for "123.5".
      const std::string cell = markdown ? "| " + value + " |" : "\">" + value + "</td>";
      EXPECT_TRUE(contains(text, cell)) << file << " lacks " << cell;
    }
    // ATE 0.4321 m and 0.0456 m as millimetres, RPE 0.0099 m/m as 9.9 mm/m, consistency
    // (metrics and the innovations counted by the report: 11/12 = 91.7 %, 7/8 = 87.5 %),
    // smoother, detection figures (point precision 0.8125 = 81.2 %, a tie rounded to even).
    for (const char* value : {"432.1 mm", "45.6 mm", "9.9 mm/m", "2.875", "91.7 %", "87.5 %",
                              "final_cost", "3.25", "81.2 %", "angle_rmse_deg", "jcbb_confidence"})
      EXPECT_TRUE(contains(text, value)) << file << " lacks " << value;
    for (const char* figure : kFigures) EXPECT_TRUE(contains(text, figure)) << file;
    // The EKF against the smoother, and the maps pairing all 4 landmarks.
    EXPECT_TRUE(contains(text, "Online estimate against the offline optimum")) << file;
    EXPECT_TRUE(contains(text, "landmarks without a partner")) << file;
  }
  const std::string html = readText(dir + "/report.html");
  EXPECT_TRUE(contains(html, "<img src=\"map.png\""));
  EXPECT_TRUE(contains(html, "<style>"));
  EXPECT_FALSE(contains(html, "<script"));  // self-contained, nothing fetched from the net
  EXPECT_TRUE(contains(readText(dir + "/report.md"), "![Landmark map](map.png)"));
}

TEST(ReportWriter, TheCausalOptimumGetsItsTableWhenTheSmootherComputedIt)
{
  // metrics.json's causal_optimum ([smoother] causal_every_steps 100, 46 samples): the ATE over
  // the samples in millimetres, the EKF's ratio to each and the RPE over the samples in mm per
  // metre (the odometry's RPE alone: it has no ATE there); no table without the entry.
  const auto dir = test_support::freshReportFolder("writer_causal");
  test_support::writeCompleteResultFolder(dir);
  writeReport(withWorld(dir));
  EXPECT_FALSE(contains(readText(dir + "/report.md"), "The causal optimum"));
  std::string metrics = readText(dir + "/metrics.json");
  metrics.insert(metrics.find('{') + 1, R"("causal_optimum":{"every_steps":100,"samples":46,
      "ate_rmse_m":{"ekf":0.0021,"smoother_causal":0.0020,"smoother":0.0007},
      "ekf_over":{"smoother_causal":1.05,"smoother":3},
      "rpe_per_m":{"odometry":0.003,"ekf":0.0046,"smoother_causal":0.0042,"smoother":0.001}},)");
  std::ofstream(dir + "/metrics.json") << metrics;
  writeReport(withWorld(dir));
  const std::string text = readText(dir + "/report.md");
  EXPECT_TRUE(contains(text, "The causal optimum (the smoother on the measurements up to each of 46 steps, every 100)"))
      << text;
  for (const char* cells : {"| odometry | - | - | 3.0 mm/m |", "| EKF | 2.1 mm | - | 4.6 mm/m |", "| causal optimum | 2.0 mm | 1.05 | 4.2 mm/m |",
                            "| smoother (whole run) | 0.7 mm | 3 | 1.0 mm/m |"})
    EXPECT_TRUE(contains(text, cells)) << cells;
  EXPECT_FALSE(contains(text, "causal optimum, true associations"));
}

TEST(ReportWriter, MissingInputLeavesItsFigureOutWithANote)
{
  const auto dir = test_support::freshReportFolder("writer_missing");
  test_support::writeCompleteResultFolder(dir);
  fs::remove(dir + "/innovations.csv");
  fs::remove(dir + "/ground_truth.tum");
  const ReportSummary summary = writeReport(withWorld(dir));
  EXPECT_FALSE(fs::exists(dir + "/innovations.png"));
  EXPECT_FALSE(fs::exists(dir + "/pose_error.png"));
  EXPECT_TRUE(fs::exists(dir + "/map.png"));
  EXPECT_TRUE(fs::exists(dir + "/trajectories.png"));
  const std::string html = readText(dir + "/report.html");
  EXPECT_TRUE(
      contains(html, "innovations.png left out: innovations.csv is not in the result folder"))
      << html;
  EXPECT_TRUE(contains(html, "pose_error.png left out: ground_truth.tum is not in the result"));
  EXPECT_FALSE(contains(html, "<img src=\"innovations.png\""));
}

TEST(ReportWriter, EmptyFolderStillGivesAReportThatSaysWhatIsMissing)
{
  const auto dir = test_support::freshReportFolder("writer_empty");
  ReportInputs inputs;
  inputs.folder = dir;
  inputs.worldUnknownBecause = "no --rawlog given";
  const ReportSummary summary = writeReport(inputs);
  for (const auto& outcome : summary.figures) EXPECT_FALSE(outcome.figure) << outcome.file;
  EXPECT_EQ(summary.sceneObjects, std::vector<std::string>{"grid"});
  const std::string md = readText(dir + "/report.md");
  EXPECT_TRUE(contains(md, "13 result file(s) not found"));
  EXPECT_TRUE(contains(md, "no --rawlog given"));
  // The paper's reference rows are there even without figures of this run.
  EXPECT_TRUE(contains(md, "| Paper: EKF-SLAM | 29.6 | 21.5 | 0.5 |"));
}

TEST(ReportWriter, MalformedInputIsAnErrorAndWritesNoReport)
{
  const auto dir = test_support::freshReportFolder("writer_malformed");
  test_support::writeCompleteResultFolder(dir);
  test_support::writeFile(dir, "ekf.tum", "0 1 2\n");
  ReportInputs inputs;
  inputs.folder = dir;
  EXPECT_THROW(writeReport(inputs), ReportInputError);
  EXPECT_FALSE(fs::exists(dir + "/report.html"));
}

// A diverging innovation covariance gives absurd bounds (the slam stage wrote 3e123 on
// home_like): the figure keeps its range for the other values and its caption says how many
// it drew on the edge and the largest, instead of squashing every panel to a line.
TEST(ReportWriter, AbsurdBoundsAreDrawnOnTheEdgeAndNamedInTheCaption)
{
  const auto dir = test_support::freshReportFolder("writer_outlier_bound");
  test_support::writeCompleteResultFolder(dir);
  std::string rows = "step,time,landmark_id,type,nu0,nu1,bound0,bound1\n";
  for (int k = 0; k < 200; ++k)
    rows += std::to_string(k) + "," + std::to_string(0.1 * k) + ",0,point,0.01,-0.01,0.05,0.05\n";
  rows += "200,20.0,0,point,0.01,-0.01,3e123,0.05\n";
  test_support::writeFile(dir, "innovations.csv", rows);
  const ReportSummary summary = writeReport(withWorld(dir));
  const auto& innovations = summary.figures.at(2);
  ASSERT_EQ(innovations.file, "innovations.png");
  ASSERT_TRUE(innovations.figure);
  // +3e123 and -3e123 of the one row: two values on the edge of the nu0 panel.
  EXPECT_TRUE(contains(innovations.figure->caption,
                       "point nu0 100.0 % (2 bound values beyond the plotted range are drawn on "
                       "its edge; the largest is 3e+123)"))
      << innovations.figure->caption;
}

// The true world is drawn in its own colour (gold, BGR 0,180,230): with the world given,
// map.png has many pixels of exactly it; without, none (nothing else is drawn in that colour,
// and anti-aliased edges of other strokes blend towards white, not towards it).
TEST(ReportWriter, MapShowsTheTrueWorldOnlyWhenKnown)
{
  const cv::Vec3b trueWorldGold(0, 180, 230);
  const auto withDir = test_support::freshReportFolder("writer_world");
  test_support::writeCompleteResultFolder(withDir);
  writeReport(withWorld(withDir));
  EXPECT_GT(pixelsOfColour(cv::imread(withDir + "/map.png"), trueWorldGold), 1000);

  const auto withoutDir = test_support::freshReportFolder("writer_no_world");
  test_support::writeCompleteResultFolder(withoutDir);
  ReportInputs inputs;
  inputs.folder = withoutDir;
  inputs.worldUnknownBecause = "no --rawlog given";
  writeReport(inputs);
  EXPECT_EQ(pixelsOfColour(cv::imread(withoutDir + "/map.png"), trueWorldGold), 0);
  EXPECT_TRUE(
      contains(readText(withoutDir + "/report.html"), "True world not shown (no --rawlog given)"));
}

// Without final_pose_error in metrics.json, Table I is computed from the files: the last EKF
// pose (0.05 + 0, 0.05 + 0 rotated by 0.008 rad, heading 0.008 rad after 8 s of 0.001 rad/s
// drift) against the true final pose (0, 0, 0): |x| = |y| = 50 mm to within the rotation of
// the origin (which is at (0,0), so none), |theta| = 0.008 rad = 0.45837 deg.
TEST(ReportWriter, FinalPoseErrorIsComputedFromTheFilesWhenMetricsLackIt)
{
  const auto dir = test_support::freshReportFolder("writer_computed_table1");
  test_support::writeCompleteResultFolder(dir);
  fs::remove(dir + "/metrics.json");
  const ResultFolder folder = readResultFolder(dir);
  ReportInputs inputs;
  inputs.folder = dir;
  const Document document = buildDocument(folder, inputs, {}, {"grid"});
  const auto& section = document.sections.at(1);
  ASSERT_EQ(section.heading, "Final pose error (the paper's Table I)");
  const auto& table = std::get<Table>(section.blocks.at(0));
  bool foundEkf = false;
  for (const auto& row : table.rows)
    if (row[0] == "EKF-SLAM")
    {
      foundEkf = true;
      // 50 mm and 0.45837 deg, at the report's 0.1 mm and 0.01 deg.
      EXPECT_EQ(row[1], "50.0");
      EXPECT_EQ(row[2], "50.0");
      EXPECT_EQ(row[3], "0.46");
      EXPECT_EQ(row[4], "ekf.tum vs ground_truth.tum");
    }
  EXPECT_TRUE(foundEkf);
}
