// The simulator's ring timing (issue 8): sequential firing with repeated values, the driver's
// clip, diffuse backscatter, and [ring_timing] in scenario files.
#include <sonarslam/core/angle.h>
#include <sonarslam/core/sonar_readings.h>
#include <sonarslam/sim/scenario.h>
#include "scenario_text.h"
#include <sonarslam/sim/simulate.h>
#include <sonarslam/sim/sonar_physics.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <utility>
#include <iostream>
#include <iterator>

namespace sonarslam::sim
{
namespace
{
using test::errorOf;
using test::replaced;

const std::string kScenarioDir = std::string(SONARSLAM_SOURCE_DIR) + "/datasets/scenarios/";

/// Noise-free, error-free physics lines for a [physics] section (tests that want exact values).
const std::string kExactPhysics = R"([physics]
range_noise_fraction = 0
range_noise_floor = 0
dropout_probability = 0
crosstalk_probability = 0
ghost_probability = 0
)";

/// 8 sensors in 4 pairs facing the four walls of a 6 m x 4 m room squarely, the robot driving
/// along x: every ping of every sensor hears its wall (specular, on the axis), and the range
/// noise makes every ping's value distinct, so a value equal to the previous publish's is a
/// repeat and a different one a new ping.
const std::string kSquareRing = R"([scenario]
seed = 4
start_time = 1700000000
rate_hz = 10
[ring]
layout = list
sensors = 0 0.1 0.05 0, 1 -0.05 0.1 90, 2 -0.1 0.05 180, 3 0.05 -0.1 -90, \
          4 0.1 -0.05 0, 5 0.05 0.1 90, 6 -0.1 -0.05 180, 7 -0.05 -0.1 -90
[ring_timing]
firing = sequential
ping_order = 0 1 2 3 4 5 6 7
ping_period_s = 0.04
first_ping_offset_s = 0.013
[physics]
dropout_probability = 0
crosstalk_probability = 0
ghost_probability = 0
[path]
start = 1 2 0
waypoints = 5 2
speed = 0.1
[wall room]
points = 0 0, 6 0, 6 4, 0 4
closed = true
)";

bool bitwiseEqual(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

/// One seed's runs of a scenario `text` and of its variant with `from` replaced by `to` (a
/// change of firing or publishing, never of the path: the same number of steps).
std::pair<std::vector<Step>, std::vector<Step>> runsOfVariant(const std::string& text,
                                                              const std::string& from,
                                                              const std::string& to,
                                                              std::uint64_t seed)
{
  auto runs = std::make_pair(simulate(Scenario::fromText(text, "base.ini"), seed),
                             simulate(Scenario::fromText(replaced(text, from, to), "variant.ini"), seed));
  EXPECT_EQ(runs.first.size(), runs.second.size());
  return runs;
}


}  // namespace

TEST(SimSequentialFiring, EachValueIsNewInAboutAThirdOfTheScansAndRepeatsAreIdentical)
{
  // A sensor pings every 8 x 0.04 = 0.32 s and the ring is published every 0.1 s; the cycle
  // is longer than the publish period, so each ping shows up in exactly one publish as a new
  // value: new in 0.1 / 0.32 = 31.25 % of the scans. Over N publishes a sensor's count of
  // new values is N * 0.3125 within +-1 (a partial cycle at either end), so each sensor's
  // fraction lies within 1.5 / N of 0.3125 (half a ping more for the first, no-echo publish).
  const auto scenario = Scenario::fromText(kSquareRing, "square_ring.ini");
  const auto steps = simulate(scenario, 4);
  const std::size_t n = steps.size();
  ASSERT_EQ(n, 401u);  // 4 m at 0.1 m/s: 40 s
  // Before their first ping (0.013 s for id 0, 0.293 s for id 7) nothing is heard. (Ring
  // indices are not ids: the ring orders its sensors by heading.)
  for (std::size_t s = 0; s < 8; ++s) EXPECT_FALSE(steps[0].scan.hasEcho(s)) << s;
  EXPECT_TRUE(steps[1].scan.hasEcho(*scenario.ring()->indexOfId(0)));
  EXPECT_FALSE(steps[1].scan.hasEcho(*scenario.ring()->indexOfId(7)));
  std::size_t totalNew = 0;
  for (std::size_t s = 0; s < 8; ++s)
  {
    std::size_t fresh = 0, lastNew = 0;
    for (std::size_t i = 1; i < n; ++i)
    {
      const auto& now = steps[i].scan.ranges[s];
      const auto& before = steps[i - 1].scan.ranges[s];
      if (!now)
      {
        // Only before the sensor's first ping (the last one, id 7, first fires at 0.293 s).
        ASSERT_LT(i, 3u) << "sensor " << s << " step " << i;
        continue;
      }
      if (before && bitwiseEqual(*now, *before)) continue;  // a repeat: the identical double
      // New values come 3 or 4 publishes apart (0.32 s / 0.1 s = 3.2).
      if (fresh > 0)
      {
        EXPECT_TRUE(i - lastNew == 3 || i - lastNew == 4) << s << " at " << i;
      }
      ++fresh;
      lastNew = i;
    }
    const double fraction = static_cast<double>(fresh) / static_cast<double>(n);
    EXPECT_NEAR(fraction, 0.1 / 0.32, 1.5 / static_cast<double>(n)) << "sensor " << s;
    totalNew += fresh;
  }
  const double measured = static_cast<double>(totalNew) / static_cast<double>(8 * n);
  std::cout << "[ measured ] new values in " << 100.0 * measured << " % of the published "
            << "readings (" << totalNew << " of " << 8 * n << "), expected 31.25 %\n";
  EXPECT_NEAR(measured, 0.3125, 1.5 / static_cast<double>(n));
}

TEST(SimSequentialFiring, AReadingIsTheTrueDistanceAtItsFiringTimeNotAtThePublishTime)
{
  // The robot drives straight at 0.5 m/s from x = 0 towards a wall at x = 5; sensor 0 looks
  // ahead from 0.1 m in front of the centre, so at time t it is 5 - 0.1 - 0.5 t from the wall.
  // Four sensors ping 40 ms apart from 0.005 s in id order: id 0 at 0.005 + 0.16 k. With no noise, the
  // reading published at t equals the distance at the latest such time <= t, and differs from
  // the distance at t by up to 0.5 x 0.16 = 0.08 m.
  const std::string text = R"([scenario]
rate_hz = 10
[ring]
layout = list
sensors = 0 0.1 0 0, 1 0 0.1 90, 2 -0.1 0 180, 3 0 -0.1 -90
[ring_timing]
firing = sequential
ping_period_s = 0.04
first_ping_offset_s = 0.005
)" + kExactPhysics + R"([path]
start = 0 0 0
waypoints = 4 0
speed = 0.5
[wall front]
points = 5 -2, 5 2
)";
  const auto scenario = Scenario::fromText(text, "toward_wall.ini");
  const auto steps = simulate(scenario, 1);
  ASSERT_EQ(steps.size(), 81u);  // 8 s
  const std::size_t ahead = *scenario.ring()->indexOfId(0);
  double largestLag = 0;
  for (const Step& step : steps)
  {
    const double t = step.time - scenario.startTime();
    const double fired = 0.005 + 0.16 * std::floor((t - 0.005) / 0.16);
    if (fired < 0)
    {
      EXPECT_FALSE(step.scan.hasEcho(ahead)) << "not fired yet at " << t;
      continue;
    }
    ASSERT_TRUE(step.scan.hasEcho(ahead)) << t;
    EXPECT_NEAR(*step.scan.ranges[ahead], 4.9 - 0.5 * fired, 1e-9) << "published at " << t;
    largestLag = std::max(largestLag, std::abs(*step.scan.ranges[ahead] - (4.9 - 0.5 * t)));
  }
  // Publishes fall 0.005 .. 0.155 s after the latest ping: up to 0.0775 m of travel.
  EXPECT_GT(largestLag, 0.07);
  EXPECT_LE(largestLag, 0.08);
}

TEST(SimSequentialFiring, SimultaneousFiringIsTheBehaviourWithoutTheSection)
{
  // firing = simultaneous (explicit, with an order and period that it ignores) must give the
  // run of a scenario without [ring_timing], bit for bit: every sensor fires at the step.
  const auto base = Scenario::fromFile(kScenarioDir + "poles.ini");
  const std::string text =
      base.text() +
      "\n[ring_timing]\nfiring = simultaneous\nping_order = 15 14 13 12 11 10 9 8 7 6 5 4 3 2 1 "
      "0\nping_period_s = 0.05\n";
  const auto explicitly = Scenario::fromText(text, "poles_simultaneous.ini");
  const auto a = simulate(base, 1), b = simulate(explicitly, 1);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i)
  {
    ASSERT_TRUE(bitwiseEqual(a[i].odometry.phi, b[i].odometry.phi)) << i;
    for (std::size_t s = 0; s < a[i].scan.ranges.size(); ++s)
    {
      const auto &ra = a[i].scan.ranges[s], &rb = b[i].scan.ranges[s];
      ASSERT_EQ(ra.has_value(), rb.has_value()) << i << " " << s;
      if (ra)
      {
        ASSERT_TRUE(bitwiseEqual(*ra, *rb)) << i << " " << s;
      }
    }
  }
}

TEST(SimSequentialFiring, OdometryDoesNotDependOnTheFiring)
{
  // Separate random streams: firing sequentially changes the sonar's draws, not the odometry's.
  const auto [a, b] = runsOfVariant(kSquareRing, "firing = sequential", "firing = simultaneous", 9);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i)
  {
    ASSERT_TRUE(bitwiseEqual(a[i].odometry.x, b[i].odometry.x)) << i;
    ASSERT_TRUE(bitwiseEqual(a[i].odometry.phi, b[i].odometry.phi)) << i;
  }
}

TEST(SimDriverClip, ReadingsAboveTheClipAreNoEcho)
{
  // A wall 3 m ahead, no noise: read as 3 m without a clip or with a clip at 3.5 m, as no echo
  // with a clip at 2.5 m (RosAria reports 5 m for it: here the no-echo value, 0 or max range).
  World world;
  world.addPolyline("wall", {{3, -2}, {3, 2}}, false);  // walked +y: its front faces -x
  ASSERT_GT(world.walls()[0].signedDistance({0, 0}), 0.0);
  PhysicsOptions exact;
  exact.rangeNoiseFraction = exact.rangeNoiseFloor = 0;
  exact.dropoutProbability = exact.crosstalkProbability = exact.ghostProbability = 0;
  Rng rng(1);
  const Pose2 ahead{0, 0, 0};
  EXPECT_NEAR(*SonarPhysics(exact, 0.15, 10.7).echoRange(world, ahead, rng), 3.0, 1e-12);
  PhysicsOptions clipped = exact;
  clipped.clipRange = 3.5;
  EXPECT_NEAR(*SonarPhysics(clipped, 0.15, 10.7).echoRange(world, ahead, rng), 3.0, 1e-12);
  clipped.clipRange = 2.5;
  const SonarPhysics physics(clipped, 0.15, 10.7);
  EXPECT_FALSE(physics.echoRange(world, ahead, rng));
  EXPECT_EQ(physics.reportedValue(physics.echoRange(world, ahead, rng)), 0.0);
  clipped.noEcho = NoEchoConvention::MaxRange;
  const SonarPhysics maxRangeConvention(clipped, 0.15, 10.7);
  EXPECT_EQ(maxRangeConvention.reportedValue(maxRangeConvention.echoRange(world, ahead, rng)),
            10.7);
  // The first echo is still the wall: the clip does not let anything behind it through.
  EXPECT_TRUE(physics.firstEcho(world, ahead));
}

TEST(SimDiffuseEcho, ObliqueWallAnswersFromItsConeEdgeOnlyAtShortRange)
{
  // A long wall along y = d facing the sensor at the origin, whose axis points 50 degrees up:
  // the wall's normal is 40 degrees off the axis, outside the wall lobe (34 degrees even at
  // 0.3 m), so there is no specular echo. With R_d = 2 m the nearest point inside the 22.5
  // degree cone is on the cone edge at 61.25 degrees: off axis theta = 11.25 deg, incidence
  // 28.75 deg, range r = d / cos(28.75 deg); heard when (2 / r)^2 exp(-(11.25/10)^2)
  // cos(28.75 deg) >= 1, i.e. for d <= d_max = 2 sqrt(exp(-1.125^2) cos(28.75 deg)) cos(28.75 deg)
  // = 0.872 m.
  const double incidence = degToRad(28.75);
  const double dMax =
      2.0 * std::sqrt(std::exp(-1.125 * 1.125) * std::cos(incidence)) * std::cos(incidence);
  EXPECT_NEAR(dMax, 0.872, 0.001);
  auto wallAt = [](double d) {
    World world;
    world.addPolyline("wall", {{5, d}, {-5, d}}, false);
    return world;
  };
  PhysicsOptions diffuse;
  diffuse.diffuseMaxRange = 2.0;
  const SonarPhysics rough(diffuse, 0.15, 10.7, degToRad(22.5));
  const SonarPhysics mirror(PhysicsOptions{}, 0.15, 10.7, degToRad(22.5));
  const Pose2 oblique{0, 0, degToRad(50)};
  for (const double d : {0.3, 0.6, dMax - 0.01})
  {
    EXPECT_FALSE(mirror.firstEcho(wallAt(d), oblique)) << d;  // a perfect mirror: silent
    const auto echo = rough.firstEcho(wallAt(d), oblique);
    ASSERT_TRUE(echo) << d;
    EXPECT_EQ(echo->source, EchoSource::DiffuseWall);
    EXPECT_NEAR(echo->range, d / std::cos(incidence), 1e-9) << d;
  }
  EXPECT_FALSE(rough.firstEcho(wallAt(dMax + 0.01), oblique));
  EXPECT_FALSE(rough.firstEcho(wallAt(2.0), oblique));
  // At normal incidence the specular echo wins: the perpendicular range, as before.
  const auto normal = rough.firstEcho(wallAt(2.0), {0, 0, degToRad(90)});
  ASSERT_TRUE(normal);
  EXPECT_EQ(normal->source, EchoSource::Wall);
  EXPECT_NEAR(normal->range, 2.0, 1e-12);
}

TEST(SimDiffuseEcho, NeverFromOutsideTheBeamCone)
{
  // A face along y = 0.1 facing the sensor (at the origin, axis along +x), from x = 0.25 to
  // 0.45: bearings 21.8 to 12.5 degrees, wholly outside the 11.25 degree half-cone; its
  // perpendicular foot (x = 0) is off the face, so no specular echo either. With a huge
  // R_d = 10 m its nearest point would be heard ((10 / 0.269)^2 exp(-2.18^2) 0.371 = 4.4 >= 1)
  // if the cone did not limit it: it must stay silent. Extended to x = 1 it enters the cone,
  // and answers from the cone edge (bearing 11.25 degrees), at 0.1 / sin(11.25 deg) = 0.513 m,
  // not from its nearer point outside the cone.
  PhysicsOptions loud;
  loud.diffuseMaxRange = 10.0;
  const SonarPhysics rough(loud, 0.15, 10.7, degToRad(22.5));
  const Pose2 axis{0, 0, 0};
  World outside;
  outside.addPolyline("face", {{0.45, 0.1}, {0.25, 0.1}}, false);
  ASSERT_GT(outside.walls()[0].signedDistance({0, 0}), 0.0);
  const double nearestStrength = rough.diffuseStrength(
      std::hypot(0.25, 0.1), std::atan2(0.1, 0.25), degToRad(90) - std::atan2(0.1, 0.25));
  EXPECT_GT(nearestStrength, 1.0);  // loud enough: only the cone keeps it silent
  // Its free ends are convex edges; keep them quiet so that only the face is under test.
  PhysicsOptions loudNoEdges = loud;
  loudNoEdges.convexEdgeMaxRange = 0.01;
  const SonarPhysics roughNoEdges(loudNoEdges, 0.15, 10.7, degToRad(22.5));
  EXPECT_FALSE(roughNoEdges.firstEcho(outside, axis));
  World entering;
  entering.addPolyline("face", {{1.0, 0.1}, {0.25, 0.1}}, false);
  const auto echo = roughNoEdges.firstEcho(entering, axis);
  ASSERT_TRUE(echo);
  EXPECT_EQ(echo->source, EchoSource::DiffuseWall);
  EXPECT_NEAR(echo->range, 0.1 / std::sin(degToRad(11.25)), 1e-9);
}

TEST(SimDiffuseEcho, OccludedDiffusePointIsSilent)
{
  // The oblique wall of the first diffuse test at d = 0.6 m, heard diffusely from its cone-edge
  // point 0.684 m away; a small screen across the line of sight to that point, with its back
  // to the sensor (so it cannot answer itself), silences it: occlusion applies to diffuse
  // echoes as to all others.
  PhysicsOptions diffuse;
  diffuse.diffuseMaxRange = 2.0;
  diffuse.convexEdgeMaxRange = 0.01;  // the screen's free ends stay quiet
  const SonarPhysics rough(diffuse, 0.15, 10.7, degToRad(22.5));
  const Pose2 oblique{0, 0, degToRad(50)};
  World world;
  world.addPolyline("wall", {{5, 0.6}, {-5, 0.6}}, false);
  ASSERT_TRUE(rough.firstEcho(world, oblique));
  // A short face crossing the line of sight to the cone-edge point (bearing 61.25 deg) at
  // half the distance, perpendicular to that line but turned away (its back to the sensor).
  const double b = degToRad(61.25), r = 0.6 / std::cos(degToRad(28.75));
  const Point2 mid{0.5 * r * std::cos(b), 0.5 * r * std::sin(b)};
  const Point2 across{-std::sin(b) * 0.05, std::cos(b) * 0.05};
  world.addPolyline("screen", {mid + across, mid - across}, false);
  ASSERT_LT(world.walls()[1].signedDistance({0, 0}), 0.0);  // its back faces the sensor
  EXPECT_FALSE(rough.firstEcho(world, oblique));
}

TEST(SimScenarioErrors, BadRingTimingNamesFileSectionAndKey)
{
  const std::string base = test::kMinimal + "[ring_timing]\nfiring = sequential\n";
  // An id the ring does not have (ids 0..7).
  std::string message = errorOf(base + "ping_order = 0 1 2 3 4 5 6 9\n");
  EXPECT_NE(message.find("broken.ini"), std::string::npos) << message;
  EXPECT_NE(message.find("[ring_timing] ping_order"), std::string::npos) << message;
  EXPECT_NE(message.find("9"), std::string::npos) << message;
  // A sensor left out, one listed twice.
  message = errorOf(base + "ping_order = 0 1 2 3 4 5 6\n");
  EXPECT_NE(message.find("[ring_timing] ping_order"), std::string::npos) << message;
  message = errorOf(base + "ping_order = 0 1 2 3 4 5 6 6\n");
  EXPECT_NE(message.find("twice"), std::string::npos) << message;
  // A typo in a key, an unknown firing mode: strict as every section.
  message = errorOf(base + "ping_perod_s = 0.04\n");
  EXPECT_NE(message.find("broken.ini"), std::string::npos) << message;
  EXPECT_NE(message.find("ping_perod_s"), std::string::npos) << message;
  message = errorOf(replaced(base, "firing = sequential", "firing = staggered"));
  EXPECT_NE(message.find("[ring_timing] firing"), std::string::npos) << message;
  // The valid order loads, and the scenario exposes it.
  const auto scenario = Scenario::fromText(base + "ping_order = 7 6 5 4 3 2 1 0\n", "ok.ini");
  EXPECT_EQ(scenario.ringTiming().firing, RingFiring::Sequential);
  EXPECT_EQ(scenario.ringTiming().pingOrder, (std::vector<int>{7, 6, 5, 4, 3, 2, 1, 0}));
}

TEST(SimScenario, PioneerOfficeIsTheFrontRingFiredSequentially)
{
  const auto scenario = Scenario::fromFile(kScenarioDir + "pioneer_office.ini");
  EXPECT_EQ(scenario.ring()->size(), 8u);
  EXPECT_DOUBLE_EQ(scenario.ring()->maxRange(), 4.335);
  EXPECT_EQ(scenario.ringTiming().firing, RingFiring::Sequential);
  EXPECT_DOUBLE_EQ(scenario.ringTiming().pingPeriod, 0.04);
  EXPECT_EQ(scenario.ringTiming().pingOrder, (std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7}));
  // The loop: 2 x (20.4 + 12.4) = 65.6 m, back at the start pose.
  EXPECT_NEAR(WaypointPath(scenario.path()).length(), 65.6, 1e-9);
  const Pose2 end = WaypointPath(scenario.path()).poseAt(1e6);
  EXPECT_NEAR(end.x, 0.8, 1e-9);
  EXPECT_NEAR(end.y, 0.8, 1e-9);
  EXPECT_NEAR(wrapToPi(end.phi), 0.0, 1e-9);
  EXPECT_DOUBLE_EQ(scenario.physics().options().clipRange, 4.335);
  EXPECT_GT(scenario.physics().options().diffuseMaxRange, 0.0);
}

namespace
{
bool sameValue(const std::optional<double>& a, const std::optional<double>& b)
{
  return a.has_value() == b.has_value() && (!a || bitwiseEqual(*a, *b));
}

/// The readings a run gives the detectors with [input] repeated_readings = drop.
std::vector<StepReadings> readingsOf(const std::vector<Step>& steps, const Scenario& scenario)
{
  ReadingTimeline timeline(scenario.ringTiming(), InputOptions{});
  std::vector<StepReadings> readings;
  for (const Step& step : steps) readings.push_back(timeline.next(step));
  return readings;
}
}  // namespace

TEST(SimFreshPublish, ListsExactlyThePingsOfLatestWithTheSameValues)
{
  // publish = fresh changes what each step lists, not the pings: the same seed gives the same
  // values bit for bit (the sonar stream is drawn in the same order), the same odometry, and
  // each step after the first lists exactly the sensors whose value is new. On this ring every
  // ping hears its wall with its own noise, so "new" is "differs from the previous step's".
  const auto latest = Scenario::fromText(kSquareRing, "latest.ini");
  const auto fresh = Scenario::fromText(
      replaced(kSquareRing, "first_ping_offset_s = 0.013", "first_ping_offset_s = 0.013\npublish = fresh"),
      "fresh.ini");
  ASSERT_EQ(latest.publish(), RingPublish::Latest);
  ASSERT_EQ(fresh.publish(), RingPublish::Fresh);
  const auto a = simulate(latest, 4), b = simulate(fresh, 4);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_TRUE(b.front().scan.listed.empty());  // the first step lists the whole ring
  std::size_t listedTotal = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
  {
    EXPECT_TRUE(a[i].scan.listed.empty()) << i;
    EXPECT_EQ(a[i].odometry.x, b[i].odometry.x) << i;
    EXPECT_EQ(a[i].odometry.phi, b[i].odometry.phi) << i;
    for (std::size_t s = 0; s < 8; ++s)
    {
      ASSERT_TRUE(sameValue(a[i].scan.ranges[s], b[i].scan.ranges[s])) << i << " " << s;
      if (i == 0) continue;
      ASSERT_EQ(b[i].scan.listed.size(), 8u);
      const bool changed = !sameValue(a[i].scan.ranges[s], a[i - 1].scan.ranges[s]);
      EXPECT_EQ(b[i].scan.isListed(s), changed) << i << " " << s;
      listedTotal += b[i].scan.isListed(s);
    }
  }
  // 2 or 3 pings per 0.1 s publish (one every 40 ms): 2.5 per step on average.
  EXPECT_NEAR(double(listedTotal) / double(a.size() - 1), 2.5, 0.05);
  // Hence the detectors' fresh readings of the two logs are the same readings: sensor, range,
  // firing time and pose (the latest log's found by the repeat test, the fresh log's listed).
  const auto ra = readingsOf(a, latest), rb = readingsOf(b, fresh);
  std::size_t echoes = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
  {
    EXPECT_EQ(ra[i].fresh, rb[i].fresh) << i;
    EXPECT_EQ(ra[i].repeated, rb[i].repeated) << i;
    ASSERT_EQ(ra[i].echoes.size(), rb[i].echoes.size()) << i;
    for (std::size_t k = 0; k < ra[i].echoes.size(); ++k)
    {
      EXPECT_EQ(ra[i].echoes[k].sensor, rb[i].echoes[k].sensor);
      EXPECT_TRUE(bitwiseEqual(ra[i].echoes[k].range, rb[i].echoes[k].range));
      EXPECT_TRUE(bitwiseEqual(ra[i].echoes[k].time, rb[i].echoes[k].time));
      EXPECT_TRUE(bitwiseEqual(ra[i].echoes[k].transducer.x, rb[i].echoes[k].transducer.x));
    }
    echoes += rb[i].echoes.size();
  }
  EXPECT_GT(echoes, 900u);  // about 2.5 x 400 pings, all heard
}

TEST(SimFreshPublish, OnPioneerOfficeDropFindsEveryEchoAndMissesOnlyNoEchoAfterNoEcho)
{
  // The Pioneer log with repeats, read with repeated_readings = drop, against the same pings
  // published once: the fresh echoes are the same readings, step by step. What drop cannot
  // tell from a repeat is a new ping whose value equals the old one: on this log (no echo
  // reported as the maximum range, clipped) only a new "no echo" after a "no echo", which
  // ends no wall run and removes no arc (the sensor's previous reading had none), so the
  // detectors and the filter do the same on both logs (tools/real_rings_table.sh).
  const auto latest = Scenario::fromFile(kScenarioDir + "pioneer_office.ini");
  std::ifstream file(kScenarioDir + "pioneer_office.ini");
  const std::string text((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  const auto fresh = Scenario::fromText(
      replaced(text, "firing = sequential", "firing = sequential\npublish = fresh"), "fresh.ini");
  const auto a = simulate(latest, 11), b = simulate(fresh, 11);
  const auto ra = readingsOf(a, latest), rb = readingsOf(b, fresh);
  ASSERT_EQ(ra.size(), rb.size());
  std::size_t freshA = 0, freshB = 0, missed = 0;
  for (std::size_t i = 0; i < ra.size(); ++i)
  {
    ASSERT_EQ(ra[i].echoes.size(), rb[i].echoes.size()) << i;
    for (std::size_t k = 0; k < ra[i].echoes.size(); ++k)
    {
      EXPECT_EQ(ra[i].echoes[k].sensor, rb[i].echoes[k].sensor) << i;
      EXPECT_TRUE(bitwiseEqual(ra[i].echoes[k].range, rb[i].echoes[k].range)) << i;
    }
    for (std::size_t s = 0; s < 8; ++s)
    {
      freshA += ra[i].fresh[s];
      freshB += rb[i].fresh[s];
      EXPECT_TRUE(!ra[i].fresh[s] || rb[i].fresh[s]) << i << " " << s;  // drop adds none
      if (rb[i].fresh[s] && !ra[i].fresh[s])
      {
        ++missed;
        EXPECT_FALSE(b[i].scan.hasEcho(s)) << i << " " << s;
        EXPECT_FALSE(b[i - 1].scan.hasEcho(s)) << i << " " << s;
      }
    }
  }
  // One ping per 40 ms over 173 s: a 0.3125 share of the 8 x 1731 published values.
  EXPECT_NEAR(double(freshB) / double(8 * a.size()), 0.3125, 0.001);
  std::cout << "[ measured ] fresh pings " << freshB << ", found by drop " << freshA
            << ", missed (no echo after no echo) " << missed << "\n";
  EXPECT_GT(missed, 0u);
}

TEST(SimFreshPublish, AStepWithoutAPingListsNoSensorAndKeepsItsOdometry)
{
  // One ping every 0.15 s against a publish every 0.1 s: a third of the publishes come after
  // no ping at all. They are still steps (same count, same odometry), listing no sensor.
  const std::string slow = replaced(kSquareRing, "ping_period_s = 0.04", "ping_period_s = 0.15");
  const auto [a, b] =
      runsOfVariant(slow, "firing = sequential", "firing = sequential\npublish = fresh", 4);
  ASSERT_EQ(a.size(), b.size());
  std::size_t empty = 0;
  for (std::size_t i = 1; i < b.size(); ++i)
  {
    std::size_t listed = 0;
    for (std::size_t s = 0; s < 8; ++s) listed += b[i].scan.isListed(s);
    EXPECT_LE(listed, 1u) << i;  // never two pings 0.15 s apart within 0.1 s
    empty += listed == 0;
    EXPECT_EQ(a[i].odometry.x, b[i].odometry.x) << i;
  }
  // Pings at 0.013 + 0.15 k: publish i (at 0.1 i) holds one when a ping falls in
  // (0.1 (i - 1), 0.1 i]; 2 of every 3 publishes do.
  EXPECT_NEAR(double(empty) / double(b.size() - 1), 1.0 / 3.0, 0.01);
}

TEST(SimScenarioErrors, BadPublishNamesTheKey)
{
  const std::string base = test::kMinimal + "[ring_timing]\nfiring = sequential\n";
  const std::string message = errorOf(base + "publish = sometimes\n");
  EXPECT_NE(message.find("broken.ini"), std::string::npos) << message;
  EXPECT_NE(message.find("[ring_timing] publish"), std::string::npos) << message;
  EXPECT_NE(message.find("sometimes"), std::string::npos) << message;
  // The rest of the section is still checked as before.
  EXPECT_NE(errorOf(base + "publish = fresh\nping_perod_s = 0.04\n").find("ping_perod_s"),
            std::string::npos);
  EXPECT_EQ(Scenario::fromText(base + "publish = fresh\nping_period_s = 0.05\n", "ok.ini")
                .ringTiming()
                .pingPeriod,
            0.05);
}

}  // namespace sonarslam::sim
