// How an MRPT-based robot uses sonarslam live: each CObservationRange goes through the
// observation processor with the odometry pose it was taken at, and the features update the
// EKF-SLAM at once. The README quotes the loop in LiveSonarSlam::onSonar.
//
// The test checks that the live path (MRPT observations, one at a time) gives exactly the
// trajectory of the batch path that `sonarslam slam` uses (io::readRun, detect::detectRun).

#include <gtest/gtest.h>
#include <mrpt/io/CFileGZInputStream.h>
#include <mrpt/obs/CObservationOdometry.h>
#include <mrpt/obs/CObservationRange.h>
#include <mrpt/serialization/CArchive.h>
#include <sonarslam/detect/feature_detector.h>
#include <sonarslam/detect/observation_processors.h>
#include <sonarslam/io/rawlog_reader.h>
#include <sonarslam/slam/odometry_noise_options.h>
#include <sonarslam/slam/slam_options.h>
#include <sonarslam/slam/slam_run.h>

namespace
{
using namespace sonarslam;

/// What a robot program keeps: the two detectors and the filter.
class LiveSonarSlam
{
 public:
  explicit LiveSonarSlam(const detect::DetectorOptions& options)
      : detector_(options),
        slam_(slam::SlamOptions{}, slam::OdometryNoiseOptions{}.model)
  {
  }

  /// Called for every sonar ring observation, with the odometry pose at its time.
  Pose2 onSonar(const mrpt::obs::CObservationRange& sonar, const mrpt::poses::CPose2D& odometry)
  {
    // Fresh readings placed at their firing time, points and lines in the robot frame.
    const detect::StepFeatures features = detector_.process(sonar, odometry);
    slam_.process(features);
    return slam_.trajectory().back().pose;  // the corrected pose, for the robot's navigation
  }

 private:
  detect::SonarObservationProcessor detector_;
  slam::SlamRun slam_;
};

/// The poles rawlog as a robot would receive it: odometry, then the sonar ring.
std::vector<Pose2> liveTrajectory(const std::string& path, const detect::DetectorOptions& options)
{
  LiveSonarSlam robot(options);
  mrpt::io::CFileGZInputStream file(path);
  auto archive = mrpt::serialization::archiveFrom(file);
  mrpt::poses::CPose2D odometry;
  std::vector<Pose2> poses;
  try
  {
    for (;;)
    {
      const auto object = archive.ReadObject();
      if (const auto odo = std::dynamic_pointer_cast<mrpt::obs::CObservationOdometry>(object))
        odometry = odo->odometry;
      else if (const auto sonar = std::dynamic_pointer_cast<mrpt::obs::CObservationRange>(object))
        poses.push_back(robot.onSonar(*sonar, odometry));
    }
  }
  catch (const mrpt::serialization::CExceptionEOF&)
  {
  }
  return poses;
}
}  // namespace

TEST(IntegrationLiveRobot, LiveObservationProcessorsGiveTheBatchTrajectory)
{
  const std::string path = std::string(SONARSLAM_SOURCE_DIR) + "/datasets/poles.rawlog";
  const detect::DetectorOptions options;  // the defaults, as config/default.ini
  const std::vector<Pose2> live = liveTrajectory(path, options);

  const io::Run run = io::readRun(path);
  slam::SlamRun batch(slam::SlamOptions{}, slam::OdometryNoiseOptions{}.model);
  for (const auto& features : detect::detectRun(run.steps, options)) batch.process(features);

  ASSERT_EQ(live.size(), run.steps.size());
  ASSERT_EQ(batch.trajectory().size(), live.size());
  for (std::size_t k = 0; k < live.size(); ++k)
  {
    // Same readings, same detectors, same filter: the same numbers.
    EXPECT_NEAR(live[k].x, batch.trajectory()[k].pose.x, 1e-9) << "step " << k;
    EXPECT_NEAR(live[k].y, batch.trajectory()[k].pose.y, 1e-9) << "step " << k;
    EXPECT_NEAR(live[k].phi, batch.trajectory()[k].pose.phi, 1e-9) << "step " << k;
  }
}
