// Observations that list part of the ring (issue 8, "the same run without repeats"): a driver
// that publishes each ping on its own gives a rawlog whose CObservationRange entries list one
// or a few of the ring's sensors. Read as scans of the known ring whose unlisted sensors have
// no fresh reading.
#include "test_steps.h"

#include <gtest/gtest.h>
#include <mrpt/io/CFileGZOutputStream.h>
#include <mrpt/obs/CObservationOdometry.h>
#include <mrpt/obs/CObservationRange.h>
#include <mrpt/serialization/CArchive.h>
#include <sonarslam/core/angle.h>
#include <sonarslam/core/sonar_readings.h>
#include <sonarslam/io/rawlog_reader.h>
#include <sonarslam/io/rawlog_writer.h>

#include <map>
#include <string>
#include <vector>

using namespace sonarslam;
using namespace sonarslam::io;

namespace
{
/// A ring of three sonars, ids 0, 1, 2, at 0, 30 and 60 degrees, 0.1 m from the centre.
mrpt::math::TPose3D poseOf(int id) { return {0.1, 0, 0, degToRad(30.0 * id), 0, 0}; }

/// An observation at `time` listing the sensors of `ranges` (id -> range; 0 = no echo).
mrpt::obs::CObservationRange::Ptr sonar(double time, const std::map<int, float>& ranges)
{
  auto obs = mrpt::obs::CObservationRange::Create();
  obs->sensorLabel = "SONAR";
  obs->timestamp = mrpt::Clock::fromDouble(time);
  obs->sensorConeApperture = static_cast<float>(degToRad(22.5));
  obs->minSensorDistance = 0.15f;
  obs->maxSensorDistance = 5.0f;
  for (const auto& [id, range] : ranges)
  {
    mrpt::obs::CObservationRange::TMeasurement m;
    m.sensorID = static_cast<uint16_t>(id);
    m.sensorPose = poseOf(id);
    m.sensedDistance = range;
    obs->sensedData.push_back(m);
  }
  return obs;
}

mrpt::obs::CObservationOdometry::Ptr odometry(double time, double x)
{
  auto obs = mrpt::obs::CObservationOdometry::Create();
  obs->timestamp = mrpt::Clock::fromDouble(time);
  obs->odometry = mrpt::poses::CPose2D(x, 0, 0);
  return obs;
}

/// Writes odometry + sonar entry pairs: entry 2k is odometry, 2k + 1 the k-th observation.
std::string logOf(const std::string& name,
                  const std::vector<mrpt::obs::CObservationRange::Ptr>& observations)
{
  const auto path = test_support::temporaryPath(name);
  mrpt::io::CFileGZOutputStream file(path);
  auto archive = mrpt::serialization::archiveFrom(file);
  for (std::size_t k = 0; k < observations.size(); ++k)
  {
    archive << *odometry(5.0 + 0.1 * double(k), 0.1 * double(k));
    archive << *observations[k];
  }
  return path;
}

std::string readError(const std::string& path)
{
  try
  {
    readRun(path);
  }
  catch (const RawlogError& e)
  {
    return e.what();
  }
  return "(no RawlogError thrown)";
}

bool contains(const std::string& text, const std::string& part)
{
  return text.find(part) != std::string::npos;
}

/// The fresh readings of each step with [input] repeated_readings = `mode`.
std::vector<StepReadings> readingsOf(const io::Run& run, RepeatedReadings mode)
{
  InputOptions input;
  input.repeatedReadings = mode;
  ReadingTimeline timeline(RingTimingOptions{}, input);
  std::vector<StepReadings> readings;
  for (const Step& step : run.steps) readings.push_back(timeline.next(step));
  return readings;
}
}  // namespace

TEST(PartialObservation, TheListedSensorsAreTheStepsOnlyFreshReadings)
{
  // Entry 1: the whole ring, 1.0 / 2.0 / no echo. Entry 3 lists only ids 0 and 2: id 0 with
  // the same 1.0 as before (a new ping that happens to equal the old one), id 2 with 3.0.
  const auto path = logOf("partial.rawlog", {sonar(5.0, {{0, 1.0f}, {1, 2.0f}, {2, 0.0f}}),
                                             sonar(5.1, {{0, 1.0f}, {2, 3.0f}})});
  const io::Run run = readRun(path);
  ASSERT_EQ(run.steps.size(), 2u);
  const SonarRing& ring = *run.steps[0].scan.ring;
  ASSERT_EQ(ring.size(), 3u);
  const std::size_t s0 = *ring.indexOfId(0), s1 = *ring.indexOfId(1), s2 = *ring.indexOfId(2);
  EXPECT_TRUE(run.steps[0].scan.listed.empty());  // the whole ring
  // Step 1 is a scan of the same ring: the unlisted id 1 keeps its value and is marked.
  const SonarScan& partial = run.steps[1].scan;
  EXPECT_EQ(partial.ring, run.steps[0].scan.ring);
  EXPECT_TRUE(partial.isListed(s0));
  EXPECT_FALSE(partial.isListed(s1));
  EXPECT_TRUE(partial.isListed(s2));
  EXPECT_NEAR(*partial.ranges[s0], 1.0, 1e-6);
  EXPECT_NEAR(*partial.ranges[s1], 2.0, 1e-6);
  EXPECT_NEAR(*partial.ranges[s2], 3.0, 1e-6);

  for (const RepeatedReadings mode : {RepeatedReadings::Drop, RepeatedReadings::Keep})
  {
    const auto readings = readingsOf(run, mode);
    // Step 0 (the first): every sensor fresh, echoes from ids 0 and 1.
    EXPECT_EQ(readings[0].fresh, (std::vector<bool>{true, true, true}));
    EXPECT_EQ(readings[0].echoes.size(), 2u);
    // Step 1: ids 0 and 2 are fresh, whatever the mode (the log says so); id 1 is not, and
    // is counted with the repeats.
    std::vector<bool> fresh(3, false);
    fresh[s0] = fresh[s2] = true;
    EXPECT_EQ(readings[1].fresh, fresh);
    EXPECT_EQ(readings[1].repeated, 1u);
    ASSERT_EQ(readings[1].echoes.size(), 2u);
    EXPECT_EQ(readings[1].echoes[0].sensor, s0);
    EXPECT_NEAR(readings[1].echoes[0].range, 1.0, 1e-6);
    EXPECT_EQ(readings[1].echoes[1].sensor, s2);
    EXPECT_NEAR(readings[1].echoes[1].range, 3.0, 1e-6);
    EXPECT_NEAR(readings[1].echoes[1].robot.x, 0.1, 1e-9);  // step 1's odometry
    // id 1's latest reading is still step 0's.
    ASSERT_TRUE(readings[1].latest[s1]);
    EXPECT_EQ(readings[1].latest[s1]->step, 0u);
  }

  // The same step published as the whole ring (id 1 repeated): drop finds only id 2 new
  // (id 0's equal value is taken for a repeat), keep takes all three.
  const auto whole = readRun(logOf("whole.rawlog", {sonar(5.0, {{0, 1.0f}, {1, 2.0f}, {2, 0.0f}}),
                                                    sonar(5.1, {{0, 1.0f}, {1, 2.0f}, {2, 3.0f}})}));
  EXPECT_EQ(readingsOf(whole, RepeatedReadings::Drop)[1].echoes.size(), 1u);
  EXPECT_EQ(readingsOf(whole, RepeatedReadings::Keep)[1].echoes.size(), 3u);
}

TEST(PartialObservation, AnObservationListingNoSensorIsAStepWithoutFreshReadings)
{
  const auto path = logOf("empty.rawlog", {sonar(5.0, {{0, 1.0f}, {1, 2.0f}, {2, 0.0f}}),
                                           sonar(5.1, {}), sonar(5.2, {{1, 2.5f}})});
  const io::Run run = readRun(path);
  ASSERT_EQ(run.steps.size(), 3u);
  EXPECT_EQ(run.steps[1].scan.listed, (std::vector<bool>{false, false, false}));
  EXPECT_NEAR(run.steps[1].odometry.x, 0.1, 1e-12);
  const auto readings = readingsOf(run, RepeatedReadings::Drop);
  EXPECT_TRUE(readings[1].echoes.empty());
  EXPECT_EQ(readings[1].repeated, 3u);
  ASSERT_EQ(readings[2].echoes.size(), 1u);
  EXPECT_NEAR(readings[2].echoes[0].range, 2.5, 1e-6);
}

TEST(PartialObservation, WriterListsOnlyTheListedSensorsAndTheRoundTripKeepsThem)
{
  const auto path = logOf("source.rawlog", {sonar(5.0, {{0, 1.0f}, {1, 2.0f}, {2, 0.0f}}),
                                            sonar(5.1, {{2, 3.0f}}), sonar(5.2, {})});
  const io::Run run = readRun(path);
  for (const auto format : {RawlogFormat::Observations, RawlogFormat::ActionSensoryFrame})
  {
    RawlogWriteOptions options;
    options.format = format;
    const auto copy = test_support::temporaryPath("copy.rawlog");
    writeRun(copy, run.steps, options);
    const io::Run back = readRun(copy);
    ASSERT_EQ(back.steps.size(), run.steps.size());
    for (std::size_t i = 0; i < run.steps.size(); ++i)
    {
      EXPECT_EQ(back.steps[i].scan.listed, run.steps[i].scan.listed) << i;
      EXPECT_EQ(back.steps[i].scan.ranges, run.steps[i].scan.ranges) << i;
    }
  }
}

TEST(PartialObservationBadInput, AnIdTheRingDoesNotHaveNamesFileEntryAndId)
{
  const auto path = logOf("unknown_id.rawlog", {sonar(5.0, {{0, 1.0f}, {1, 2.0f}, {2, 0.0f}}),
                                                sonar(5.1, {{7, 3.0f}})});
  const std::string message = readError(path);
  EXPECT_TRUE(contains(message, path)) << message;
  EXPECT_TRUE(contains(message, "entry 3")) << message;
  EXPECT_TRUE(contains(message, "sonar id 7")) << message;
  EXPECT_TRUE(contains(message, "ids 0 1 2")) << message;
}

TEST(PartialObservationBadInput, AFirstObservationListingPartOfTheRingIsRefused)
{
  // Entry 1 lists only id 0: its "ring" is one sonar; the whole ring in entry 3 then names
  // ids that ring does not have. Its geometry cannot be known before it is listed whole.
  const auto path = logOf("partial_first.rawlog", {sonar(5.0, {{0, 1.0f}}),
                                                   sonar(5.1, {{0, 1.0f}, {1, 2.0f}, {2, 0.0f}})});
  const std::string message = readError(path);
  EXPECT_TRUE(contains(message, "entry 3")) << message;
  EXPECT_TRUE(contains(message, "sonar id 1")) << message;
  EXPECT_TRUE(contains(message, "first observation of a sensor label must list its whole ring"))
      << message;
}

TEST(PartialObservationBadInput, OtherPosesBeamsOrTwiceTheSameIdAreRefused)
{
  auto moved = sonar(5.1, {{2, 3.0f}});
  moved->sensedData[0].sensorPose.x = 0.2;
  std::string message = readError(logOf("moved.rawlog", {sonar(5.0, {{0, 1.0f}, {1, 2.0f}, {2, 0.0f}}), moved}));
  EXPECT_TRUE(contains(message, "entry 3")) << message;
  EXPECT_TRUE(contains(message, "sonar id 2 at the pose (0.2")) << message;

  auto narrow = sonar(5.1, {{2, 3.0f}});
  narrow->sensorConeApperture = static_cast<float>(degToRad(15.0));
  message = readError(logOf("narrow.rawlog", {sonar(5.0, {{0, 1.0f}, {1, 2.0f}, {2, 0.0f}}), narrow}));
  EXPECT_TRUE(contains(message, "another beam")) << message;

  auto twice = sonar(5.1, {{2, 3.0f}});
  twice->sensedData.push_back(twice->sensedData[0]);
  message = readError(logOf("twice.rawlog", {sonar(5.0, {{0, 1.0f}, {1, 2.0f}, {2, 0.0f}}), twice}));
  EXPECT_TRUE(contains(message, "sonar id 2 twice")) << message;
}
