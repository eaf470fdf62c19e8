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

/// The TBF point processor and the detector it adapts, both with stable intersections off so
/// that a short run finds features at most steps.
struct TbfProcessorAndDetector
{
  TbfOptions tbf = [] {
    TbfOptions o;
    o.stableIntersections = false;
    return o;
  }();
  TbfObservationProcessor processor{tbf, WallRejectionOptions{}};
  TbfPointDetector direct{tbf, WallRejectionOptions{}};
};
}  // namespace

TEST(DetectObservationProcessors, PointProcessorMatchesTheDetectorAndConvertsToBearingRange)
{
  const auto ring = synthetic::uniformRing();
  const Point2 reflector{2.0, 1.0};
  TbfProcessorAndDetector tbf;
  int compared = 0;
  for (int k = 0; k < 20; ++k)
  {
    const Pose2 robot(0.05 * k, 0.0, degToRad(3.0 * k));
    const SonarScan scan = synthetic::pointEchoScan(ring, robot, reflector);
    const auto obs = observationOf(scan, 1000.0 + 0.1 * k);
    const auto expected = tbf.direct.process(robot, scan, k);
    const auto bearingRange =
        tbf.processor.processToBearingRange(obs, mrpt::poses::CPose2D(robot.x, robot.y, robot.phi));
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

TEST(DetectObservationProcessors, PerPingObservationsAreScansOfTheKnownRing)
{
  // A driver that publishes each ping on its own: the whole 16-ring first, then observations
  // listing two sonars each (k and k + 1), driving along a wall. The processor reads each as
  // a scan of the known ring whose 14 unlisted sonars keep their values and have no fresh
  // reading, so it gives what the detectors give on those steps built by hand (read as rings
  // of their own, the two-sonar observations would be 2-sonar rings with every value fresh).
  const auto ring = synthetic::uniformRing();
  SonarObservationProcessor processor{DetectorOptions{}};
  FeatureDetector direct{DetectorOptions{}};
  std::vector<std::optional<double>> values(ring->size());
  std::size_t lines = 0;
  for (int k = 0; k < 40; ++k)
  {
    const Pose2 robot(0.05 * k, 0.0, 0.0);
    const SonarScan pinged = synthetic::wallEchoScan(ring, robot, 1.5, degToRad(90.0));
    Step step;
    step.index = std::size_t(k);
    step.time = 1000.0 + 0.1 * k;
    step.odometry = robot;
    step.scan.ring = ring;
    if (k > 0) step.scan.listed.assign(ring->size(), false);
    for (std::size_t i = 0; i < ring->size(); ++i)
      if (k == 0 || i == std::size_t(k) % 16 || i == std::size_t(k + 1) % 16)
      {
        values[i] = pinged.ranges[i];
        if (k > 0) step.scan.listed[i] = true;
      }
    step.scan.ranges = values;
    const auto obs = observationOf(step.scan, step.time);
    ASSERT_EQ(obs.sensedData.size(), k == 0 ? 16u : 2u);
    const StepFeatures got = processor.process(obs, mrpt::poses::CPose2D(robot.x, robot.y, 0));
    const StepFeatures expected = direct.process(step);
    EXPECT_EQ(got.freshReadings, k == 0 ? 16u : 2u) << k;
    EXPECT_EQ(got.repeatedReadings, k == 0 ? 0u : 14u) << k;
    ASSERT_EQ(got.readings.size(), expected.readings.size()) << k;
    for (std::size_t r = 0; r < got.readings.size(); ++r)
    {
      EXPECT_EQ(got.readings[r].sensor, expected.readings[r].sensor) << k;
      EXPECT_NEAR(got.readings[r].range, expected.readings[r].range, 1e-5) << k;
      // The filter weighs each reading with the sonar's noise ([line_detector] 2 mm and 0.5 %
      // of the range, independent): sqrt(0.002^2 + (0.005 d)^2), 7.6 mm at 1.5 m.
      const double d = expected.readings[r].range;
      EXPECT_NEAR(expected.readings[r].rangeStd, std::sqrt(0.002 * 0.002 + 0.005 * d * 0.005 * d), 1e-12) << k;
    }
    ASSERT_EQ(got.lines.size(), expected.lines.size()) << k;
    ASSERT_EQ(got.points.size(), expected.points.size()) << k;
    lines += got.lines.size();
  }
  EXPECT_GT(lines, 0u);  // the wall at y = 1.5, seen by the sonars facing it
}

TEST(DetectObservationProcessors, AnObservationTheRingRefusesNamesLabelAndIdAndChangesNothing)
{
  const auto ring = synthetic::uniformRing();
  const auto scanAt = [&](int k) {
    return synthetic::pointEchoScan(ring, Pose2(0.05 * k, 0, 0), Point2{2.0, 1.0});
  };
  ObservationScanner scanner, untouched;
  scanner.scan(observationOf(scanAt(0), 1000.0));
  untouched.scan(observationOf(scanAt(0), 1000.0));
  // A per-ping observation naming sonar 40 of a 16-ring (ids 0..15).
  SonarScan partial = scanAt(1);
  partial.listed.assign(ring->size(), false);
  partial.listed[3] = true;
  auto bad = observationOf(partial, 1000.1);
  bad.sensedData[0].sensorID = 40;
  try
  {
    scanner.scan(bad);
    FAIL() << "an unknown sonar id was accepted";
  }
  catch (const std::invalid_argument& e)
  {
    const std::string message = e.what();
    EXPECT_NE(message.find("range observation 'SONAR'"), std::string::npos) << message;
    EXPECT_NE(message.find("sonar id 40"), std::string::npos) << message;
  }
  // check() takes nothing in: a partial observation checked, not committed, leaves the next
  // scan as it would have been.
  // The sonar that hears the reflector (ring index, not id: the ring orders by heading),
  // 5 cm nearer at step 1 than at step 0.
  std::size_t heard = 0;
  while (heard < ring->size() && !scanAt(0).ranges[heard]) ++heard;
  ASSERT_TRUE(heard < ring->size() && partial.ranges[heard]);
  ASSERT_NE(*partial.ranges[heard], *scanAt(0).ranges[heard]);
  partial.listed[3] = false;
  partial.listed[heard] = true;
  scanner.check(observationOf(partial, 1000.1));
  partial.listed[heard] = false;
  partial.listed[(heard + 4) % ring->size()] = true;
  const auto next = observationOf(partial, 1000.2);
  const SonarScan a = scanner.scan(next), b = untouched.scan(next);
  EXPECT_EQ(a.ranges, b.ranges);
  EXPECT_EQ(a.listed, b.listed);
  EXPECT_EQ(a.ring, scanner.check(observationOf(scanAt(0), 1000.3)).ring);
  // The hearing sonar's value is still step 0's (the checked observation's was not taken in).
  ASSERT_TRUE(a.ranges[heard]);
  EXPECT_NEAR(*a.ranges[heard], *scanAt(0).ranges[heard], 1e-6);
}

TEST(DetectObservationProcessors, PerPingObservationsGiveTheTbfProcessorTheListedReadingsOnly)
{
  // The point processor on a per-ping stream (the whole ring first, then observations listing
  // four adjacent sonars each, turning through the ring twice per eight steps) while the robot
  // turns in place next to a pole: it must give what TbfPointDetector gives on the same steps
  // built by hand as whole-ring scans whose listed mask names the fresh sonars. Read as rings
  // of their own, the four-sonar observations would be a different ring every step and the
  // window would hold arcs of sonars that never pinged again.
  const auto ring = synthetic::uniformRing();
  const Point2 reflector{1.2, 0.4};
  TbfProcessorAndDetector tbf;
  std::vector<std::optional<double>> values(ring->size());
  std::size_t features = 0;
  for (int k = 0; k < 48; ++k)
  {
    const Pose2 robot(0.02 * k, 0.0, degToRad(4.0 * k));
    const SonarScan pinged = synthetic::pointEchoScan(ring, robot, reflector);
    SonarScan scan;
    scan.ring = ring;
    if (k > 0) scan.listed.assign(ring->size(), false);
    for (std::size_t i = 0; i < ring->size(); ++i)
      if (k == 0 || (i / 4) == std::size_t(k) % 4)
      {
        values[i] = pinged.ranges[i];
        if (k > 0) scan.listed[i] = true;
      }
    scan.ranges = values;
    const auto obs = observationOf(scan, 1000.0 + 0.1 * k);
    ASSERT_EQ(obs.sensedData.size(), k == 0 ? 16u : 4u);
    const auto got = tbf.processor.process(obs, robot);
    const auto expected = tbf.direct.process(robot, scan, std::size_t(k));
    ASSERT_EQ(got.size(), expected.size()) << k;
    for (std::size_t i = 0; i < got.size(); ++i)
    {
      EXPECT_NEAR(got[i].position.x, expected[i].position.x, 1e-5) << k;
      EXPECT_NEAR(got[i].position.y, expected[i].position.y, 1e-5) << k;
    }
    features += got.size();
  }
  EXPECT_GT(features, 0u);  // the pole, heard by the sonars turning past it
}

TEST(DetectObservationProcessors, PerPingObservationsGiveALineOnlyWhenTheirMiddleSonarPinged)
{
  // A robot standing 1.5 m from the wall y = 1.5 (to its left): the whole 16-ring first, one
  // line (the triplet around the sonar facing the wall, at 90 degrees). Then a driver
  // publishing each ping on its own lists one sonar per observation, a full cycle of 16. The
  // values of the other 15 are earlier pings, whose line was given when they were new: the
  // processor gives the wall again only at the observation listing the 90-degree sonar, two
  // lines in all. Read as whole rings (every value taken as new), the stale triplet would give
  // the same line at all 17 observations.
  const auto ring = synthetic::uniformRing();
  std::size_t facing = 0;
  for (std::size_t i = 0; i < ring->size(); ++i)
    if (std::abs(angleDifference(ring->sensor(i).onRobot.phi, degToRad(90.0))) < 1e-9) facing = i;
  ASSERT_NEAR(ring->sensor(facing).onRobot.phi, degToRad(90.0), 1e-9);
  const SonarScan pinged = synthetic::wallEchoScan(ring, Pose2(0, 0, 0), 1.5, degToRad(90.0));
  LineObservationProcessor processor{LineDetectorOptions{}};
  const auto first = processor.process(observationOf(pinged, 1000.0));
  ASSERT_EQ(first.size(), 1u);
  EXPECT_EQ(first[0].middleSensor, facing);
  std::size_t lines = first.size();
  for (std::size_t k = 0; k < ring->size(); ++k)
  {
    SonarScan scan = pinged;
    scan.listed.assign(ring->size(), false);
    scan.listed[k] = true;
    const auto obs = observationOf(scan, 1000.1 + 0.1 * double(k));
    ASSERT_EQ(obs.sensedData.size(), 1u);
    const auto got = processor.process(obs);
    EXPECT_EQ(got.size(), k == facing ? 1u : 0u) << "observation listing sonar " << k;
    if (k == facing && got.size() == 1)
    {
      EXPECT_NEAR(got[0].rho, 1.5, 1e-5);
      EXPECT_NEAR(got[0].alpha, degToRad(90.0), 1e-5);
    }
    lines += got.size();
  }
  EXPECT_EQ(lines, 2u);
}
