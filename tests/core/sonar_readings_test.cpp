// The firing schedule ([ring_timing]) and the reading timeline: repeats dropped, each fresh
// reading placed at its firing time, bad streams and schedules named.
#include <gtest/gtest.h>
#include <mrpt/config/CConfigFileMemory.h>
#include <sonarslam/core/angle.h>
#include <sonarslam/core/option_reader.h>
#include <sonarslam/core/sonar_readings.h>

#include <memory>

using namespace sonarslam;

namespace
{
/// Four sonars at 90, 30, -30, -90 degrees on a 0.2 m circle, ids 10..13.
std::shared_ptr<const SonarRing> fourRing()
{
  std::vector<SonarSensor> sensors;
  const double headings[4] = {90, 30, -30, -90};
  for (int i = 0; i < 4; ++i)
  {
    const double h = degToRad(headings[i]);
    sensors.push_back({10 + i, Pose2(0.2 * std::cos(h), 0.2 * std::sin(h), h)});
  }
  return std::make_shared<const SonarRing>(sensors, degToRad(20), 0.1, 5.0);
}

RingTimingOptions sequential(double period, double offset)
{
  RingTimingOptions timing;
  timing.firing = RingFiring::Sequential;
  timing.pingOrder = {10, 11, 12, 13};
  timing.pingPeriod = period;
  timing.firstPingOffset = offset;
  return timing;
}

Step stepAt(std::size_t index, double time, const Pose2& odometry,
            const std::vector<std::optional<double>>& ranges)
{
  static const auto ring = fourRing();
  Step step;
  step.index = index;
  step.time = time;
  step.odometry = odometry;
  step.scan = {ring, ranges};
  return step;
}
}  // namespace

TEST(CoreFiringSchedule, SequentialPingsFollowTheOrderAndThePeriod)
{
  // Origin 100 s + 0.013 s offset, 0.04 s per ping, 4 pings a cycle (0.16 s): sensor id 12
  // (third in the order) fires at 100.093, 100.253, ...; at 100.3 its latest ping is 100.253.
  // Ring indices follow the headings (id 13 at -90 degrees is index 0), not the ids.
  const auto ring = fourRing();
  const FiringSchedule schedule(sequential(0.04, 0.013), *ring, 100.0);
  const std::size_t id12 = *ring->indexOfId(12), id10 = *ring->indexOfId(10);
  EXPECT_NEAR(schedule.cycle(), 0.16, 1e-12);
  EXPECT_NEAR(schedule.latestFiring(id12, 100.3), 100.253, 1e-9);
  EXPECT_NEAR(schedule.latestFiring(id12, 100.253), 100.253, 1e-9);  // at the ping itself
  EXPECT_NEAR(schedule.nextFiring(id12, 100.253), 100.413, 1e-9);
  EXPECT_NEAR(schedule.latestFiring(id10, 100.05), 100.013, 1e-9);
}

TEST(CoreFiringSchedule, SimultaneousFiringIsTheObservationTime)
{
  const FiringSchedule schedule(RingTimingOptions{}, *fourRing(), 100.0);
  EXPECT_EQ(schedule.latestFiring(3, 123.4), 123.4);
  EXPECT_EQ(schedule.cycle(), 0.0);
}

TEST(CoreFiringSchedule, AnOrderThatDoesNotMatchTheRingNamesTheKeyAndTheIds)
{
  RingTimingOptions timing = sequential(0.04, 0);
  timing.source = "robot.ini [ring_timing]";
  timing.pingOrder = {10, 11, 12, 99};
  try
  {
    FiringSchedule(timing, *fourRing(), 0);
    FAIL() << "unknown id accepted";
  }
  catch (const ConfigError& e)
  {
    EXPECT_NE(std::string(e.what()).find("robot.ini [ring_timing] ping_order: sensor id 99 is not in the ring (its ids: 13 12 11 10)"),
              std::string::npos)
        << e.what();
  }
  timing.pingOrder = {10, 11, 12};
  EXPECT_THROW(FiringSchedule(timing, *fourRing(), 0), ConfigError);  // sensor 13 left out
  timing.pingOrder = {10, 11, 12, 12};
  EXPECT_THROW(FiringSchedule(timing, *fourRing(), 0), ConfigError);  // listed twice
}

TEST(CoreRingTimingOptions, ReadsTheSectionStrictly)
{
  mrpt::config::CConfigFileMemory ini(
      "[ring_timing]\nfiring = sequential\nping_order = 3 1 2\nping_period_s = 0.05\n");
  RingTimingOptions timing;
  timing.loadFromConfigFile(ini, "ring_timing");
  EXPECT_EQ(timing.firing, RingFiring::Sequential);
  EXPECT_EQ(timing.pingOrder, (std::vector<int>{3, 1, 2}));
  EXPECT_DOUBLE_EQ(timing.pingPeriod, 0.05);
  mrpt::config::CConfigFileMemory typo("[ring_timing]\nping_perod_s = 0.05\n");
  EXPECT_THROW(timing.loadFromConfigFile(typo, "ring_timing"), ConfigError);
}

TEST(CoreReadingTimeline, DropsRepeatsAndPlacesFreshReadingsAtTheirFiringTime)
{
  // The robot drives +x at 1 m/s; steps at 0, 0.1 s. Sequential pings every 0.04 s from
  // t = 0.013 (ids 10, 11, 12, 13, 10, ...): id 11 fires at 0.053. Ring indices follow the
  // headings: index 0 = id 13 (-90 deg), 1 = id 12, 2 = id 11 (30 deg), 3 = id 10.
  ReadingTimeline timeline(sequential(0.04, 0.013), InputOptions{});
  const auto first = timeline.next(stepAt(0, 0.0, Pose2(0, 0, 0), {1.0, 2.0, 3.0, 4.0}));
  EXPECT_EQ(first.echoes.size(), 4u);  // the first scan: everything is new
  // Step 1: indices 0 and 3 repeat their values, 1 reports no echo, 2 has a new value.
  const auto second =
      timeline.next(stepAt(1, 0.1, Pose2(0.1, 0, 0), {1.0, std::nullopt, 2.5, 4.0}));
  EXPECT_EQ(second.repeated, 2u);
  EXPECT_EQ(second.fresh, (std::vector<bool>{false, true, true, false}));
  ASSERT_EQ(second.echoes.size(), 1u);
  const SonarReading& reading = second.echoes[0];
  EXPECT_EQ(reading.sensor, 2u);
  EXPECT_NEAR(reading.time, 0.053, 1e-9);
  // Odometry interpolated between (0, 0) at 0 s and (0.1, 0) at 0.1 s: x = 0.053 m.
  EXPECT_NEAR(reading.robot.x, 0.053, 1e-9);
  EXPECT_NEAR(reading.transducer.x, 0.053 + 0.2 * std::cos(degToRad(30)), 1e-9);
  // The repeated value of index 0 still points at the reading it repeats (step 0).
  ASSERT_TRUE(second.latest[0]);
  EXPECT_EQ(second.latest[0]->step, 0u);
  EXPECT_FALSE(second.latest[1]);
  EXPECT_EQ(timeline.repeatedCount(), 2u);
}

TEST(CoreReadingTimeline, KeepMakesEveryValueAReading)
{
  InputOptions keep;
  keep.repeatedReadings = RepeatedReadings::Keep;
  ReadingTimeline timeline(RingTimingOptions{}, keep);
  timeline.next(stepAt(0, 0.0, Pose2(0, 0, 0), {1.0, 2.0, 3.0, 4.0}));
  const auto second = timeline.next(stepAt(1, 0.1, Pose2(0.1, 0, 0), {1.0, 2.0, 3.0, 4.0}));
  EXPECT_EQ(second.repeated, 0u);
  EXPECT_EQ(second.echoes.size(), 4u);
  EXPECT_EQ(second.echoes[0].robot.x, 0.1);  // simultaneous: at the observation's pose
}

TEST(CoreReadingTimeline, TimeGoingBackwardsAndOdometryGapsAreErrors)
{
  ReadingTimeline timeline(RingTimingOptions{}, InputOptions{});
  timeline.next(stepAt(0, 5.0, Pose2(0, 0, 0), {1.0, 2.0, 3.0, 4.0}));
  EXPECT_THROW(timeline.next(stepAt(1, 4.9, Pose2(0, 0, 0), {1.1, 2.0, 3.0, 4.0})),
               ReadingStreamError);

  // A 3.1 s gap in the odometry: sensor 1's ping at 3.093 s lies inside it.
  ReadingTimeline gapped(sequential(0.04, 0.013), InputOptions{});
  gapped.next(stepAt(0, 0.0, Pose2(0, 0, 0), {1.0, 2.0, 3.0, 4.0}));
  try
  {
    gapped.next(stepAt(1, 3.1, Pose2(1, 0, 0), {1.1, 2.1, 3.1, 4.1}));
    FAIL() << "gap accepted";
  }
  catch (const ReadingStreamError& e)
  {
    EXPECT_NE(std::string(e.what()).find("odometry gap of 3.1 s between steps 0 and 1"),
              std::string::npos)
        << e.what();
  }
}
