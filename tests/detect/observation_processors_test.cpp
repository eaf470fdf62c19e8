// The MRPT observation-processor adapters give what the core-type detectors give, and the
// bearing-range form carries range, yaw, pitch 0, landmark id -1, label and timestamp.
#include <gtest/gtest.h>
#include <sonarslam/core/angle.h>
#include <sonarslam/core/observation_conversion.h>
#include <sonarslam/detect/observation_processors.h>

#include <mrpt/obs/CObservationBearingRange.h>
#include <mrpt/obs/CObservationRange.h>
#include <mrpt/poses/CPose2D.h>

#include <cmath>

#include "synthetic_scans.h"

using namespace sonarslam;
using namespace sonarslam::detect;

namespace
{
mrpt::obs::CObservationRange observationOf(const SonarScan& scan, double time)
{
  mrpt::obs::CObservationRange obs;
  scanToObservation(scan, obs);
  obs.sensorLabel = "SONAR";
  obs.timestamp = mrpt::Clock::fromDouble(time);
  return obs;
}
}  // namespace

TEST(DetectObservationProcessors, PointProcessorMatchesTheDetectorAndConvertsToBearingRange)
{
  const auto ring = synthetic::uniformRing();
  const Point2 reflector{2.0, 1.0};
  TbfOptions tbf;
  tbf.stableIntersections = false;  // so that this short run finds features at most steps
  TbfObservationProcessor processor{tbf, WallRejectionOptions{}};
  TbfPointDetector direct{tbf, WallRejectionOptions{}};
  int compared = 0;
  for (int k = 0; k < 20; ++k)
  {
    const Pose2 robot(0.05 * k, 0.0, degToRad(3.0 * k));
    const SonarScan scan = synthetic::pointEchoScan(ring, robot, reflector);
    const auto obs = observationOf(scan, 1000.0 + 0.1 * k);
    const auto expected = direct.process(robot, scan, k);
    const auto bearingRange =
        processor.processToBearingRange(obs, mrpt::poses::CPose2D(robot.x, robot.y, robot.phi));
    ASSERT_EQ(bearingRange->sensedData.size(), expected.size());
    EXPECT_EQ(bearingRange->sensorLabel, "SONAR");
    EXPECT_EQ(bearingRange->timestamp, obs.timestamp);
    for (std::size_t i = 0; i < expected.size(); ++i)
    {
      const auto& m = bearingRange->sensedData[i];
      const auto& p = expected[i].position;
      EXPECT_NEAR(m.range, std::hypot(p.x, p.y), 1e-5);
      EXPECT_NEAR(m.yaw, std::atan2(p.y, p.x), 1e-5);
      EXPECT_EQ(m.pitch, 0.0f);
      EXPECT_EQ(m.landmarkID, -1);
      ++compared;
    }
  }
  EXPECT_GT(compared, 5);
}

TEST(DetectObservationProcessors, LineProcessorFindsTheWallOfAnObservation)
{
  const auto ring = synthetic::uniformRing();
  const auto obs = observationOf(synthetic::wallEchoScan(ring, Pose2(0, 0, 0), 2.0, 0.0), 5.0);
  LineObservationProcessor processor{LineDetectorOptions{}};
  const auto lines = processor.process(obs);
  ASSERT_EQ(lines.size(), 1u);
  // The default tangent fit is exact on specular echoes (see line_detector_test.cpp); the
  // observation stores ranges as float, hence 1e-5.
  EXPECT_NEAR(lines[0].rho, 2.0, 1e-5);
  EXPECT_NEAR(lines[0].alpha, 0.0, 1e-5);
}
