// RecordFiles' innovation figures (metrics.json "innovation"), on hand-made records.

#include <sonarslam/slam/record_files.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <unistd.h>

namespace fs = std::filesystem;
using sonarslam::results::Innovation;
using sonarslam::results::LandmarkType;

namespace
{
/// A point feature whose correlation count doubled its variance (bound alone / sqrt(2)).
Innovation feature(double nu0, double nu1, double bound)
{
  Innovation i;
  i.innovation = {nu0, nu1};
  i.bound2Sigma = {bound, bound};
  i.bound2SigmaAlone = i.bound2Sigma / std::sqrt(2.0);
  return i;
}

/// A reading whose correlation count quadrupled its variance (sigma alone / 2).
Innovation reading(LandmarkType type, double nu, double sigma)
{
  Innovation i;
  i.type = type;
  i.innovation = {nu, 0.0};
  i.bound2Sigma = {2 * sigma, 0.0};
  i.bound2SigmaAlone = {sigma, 0.0};
  i.components = 1;
  return i;
}
}  // namespace

TEST(SlamRecordFiles, FeaturesCountInTheFractionAndReadingsInTheirRmsPerType)
{
  // Two feature rows, 3 of their 4 components inside the bound: 0.75. Point readings at
  // 0.5 and 1.5 sigma: rms sqrt((0.25 + 2.25) / 2) = sqrt(1.25); one wall reading at -0.2
  // sigma: 0.2. The readings stay out of the fraction. Alone (the bounds / sqrt(2) for the
  // features, / 2 for the readings): the features' 0.1, -0.1 and 0.05 stay inside 0.141, 0.3
  // does not; the point readings are at 1 and 3 sigma alone (sigma alone 0.01), one inside;
  // the wall's at 0.4 sigma alone, inside. Points 4 of 6 components, lines 1 of 1.
  const fs::path dir = fs::temp_directory_path() / ("sonarslam_record_files_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  {
    const std::vector<sonarslam::Pose2> noTruth;
    sonarslam::slam::RecordFiles files(dir.string() + "/", noTruth, nullptr);
    sonarslam::slam::StepReport report;
    report.innovations = {feature(0.1, 0.3, 0.2), feature(-0.1, 0.05, 0.2),
                          reading(LandmarkType::Point, 0.01, 0.02), reading(LandmarkType::Point, -0.03, 0.02),
                          reading(LandmarkType::Line, -0.002, 0.01)};
    files.record({}, report);
    EXPECT_DOUBLE_EQ(files.innovationsWithin(), 0.75);
    EXPECT_EQ(files.readingRows(), 3u);
    EXPECT_EQ(files.readingRows(LandmarkType::Point), 2u);
    EXPECT_DOUBLE_EQ(files.readingRmsNormalised(LandmarkType::Point), std::sqrt(1.25));
    EXPECT_DOUBLE_EQ(files.readingRmsNormalised(LandmarkType::Line), 0.2);
    // With their sigma alone: points at 1 and 3 sigma, sqrt((1 + 9) / 2); the wall at 0.4.
    EXPECT_DOUBLE_EQ(files.readingRmsAlone(LandmarkType::Point), std::sqrt(5.0));
    EXPECT_DOUBLE_EQ(files.readingRmsAlone(LandmarkType::Line), 0.4);
    EXPECT_EQ(files.components(LandmarkType::Point), 6u);
    EXPECT_DOUBLE_EQ(files.withinAlone(LandmarkType::Point), 4.0 / 6.0);
    EXPECT_DOUBLE_EQ(files.withinAlone(LandmarkType::Line), 1.0);
  }
  fs::remove_all(dir);
}
