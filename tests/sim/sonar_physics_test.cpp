// Analytic cases of the echo physics, with the noise-free first echo (DESIGN.md section 3).
#include <sonarslam/core/angle.h>
#include <sonarslam/sim/sonar_physics.h>

#include <gtest/gtest.h>

#include <cmath>

namespace sonarslam::sim
{
namespace
{
// The Polaroid ranging window of the paper's robot: 0.15 m blanking, 10.7 m listening.
constexpr double kMinRange = 0.15, kMaxRange = 10.7;

SonarPhysics defaultPhysics() { return SonarPhysics(PhysicsOptions{}, kMinRange, kMaxRange); }

/// The lobe half-width the amplitude model predicts, computed here from its formula
/// (s = (R/r)^k exp(-(theta/sigma)^2) >= 1) rather than through the class under test.
double predictedLobeDeg(double onAxisMaxRange, double range)
{
  const PhysicsOptions o;
  return o.beamSigmaDeg * std::sqrt(o.spreadingExponent * std::log(onAxisMaxRange / range));
}

Pose2 sensorAt(double x, double y, double headingDeg) { return {x, y, degToRad(headingDeg)}; }

/// A single wall along y = 2 facing -y (walked from +x to -x, its front is on the left).
World wallAtYTwo()
{
  World world;
  world.addPolyline("wall", {{5, 2}, {-5, 2}}, false);
  return world;
}
}  // namespace

TEST(SimWallEcho, ReturnsExactlyThePerpendicularDistanceInsideTheLobe)
{
  const World world = wallAtYTwo();
  const auto physics = defaultPhysics();
  // The transducer at y = 0.1: perpendicular distance 1.9 m whatever the heading, as long as
  // the wall normal (here straight up, 90 deg) is inside the lobe.
  for (double offAxisDeg : {0.0, 10.0, -15.0, 25.0})
  {
    const auto echo = physics.firstEcho(world, sensorAt(0.3, 0.1, 90.0 + offAxisDeg));
    ASSERT_TRUE(echo) << "off axis " << offAxisDeg;
    EXPECT_EQ(echo->source, EchoSource::Wall);
    EXPECT_NEAR(echo->range, 1.9, 1e-12);
  }
}

TEST(SimWallEcho, IsSilentWhenTheNormalIsOutsideTheLobe)
{
  const World world = wallAtYTwo();
  const auto physics = defaultPhysics();
  const double lobe = predictedLobeDeg(PhysicsOptions{}.wallMaxRange, 1.9);  // 28.1 deg
  EXPECT_NEAR(radToDeg(physics.lobeHalfWidth(EchoSource::Wall, 1.9)), lobe, 1e-9);
  EXPECT_TRUE(physics.firstEcho(world, sensorAt(0, 0.1, 90.0 + lobe - 0.5)));
  EXPECT_FALSE(physics.firstEcho(world, sensorAt(0, 0.1, 90.0 + lobe + 0.5)));
  EXPECT_FALSE(physics.firstEcho(world, sensorAt(0, 0.1, 90.0 - lobe - 0.5)));
  EXPECT_FALSE(physics.firstEcho(world, sensorAt(0, 0.1, 0.0)));  // grazing: no echo
}

TEST(SimWallEcho, LobeReachesPastTheRingSpacingSoThreeAdjacentSonarsSeeOneWall)
{
  // The paper's line detector needs sensors 22.5 deg off the wall normal to hear the wall.
  const auto physics = defaultPhysics();
  for (double range : {0.5, 1.0, 2.0, 3.0, 4.0})
    EXPECT_GT(radToDeg(physics.lobeHalfWidth(EchoSource::Wall, range)), 22.5 + 1.0) << range;
}

TEST(SimWallEcho, NeedsTheFootOfThePerpendicularOnTheFaceAndTheFrontSide)
{
  World world;
  world.addPolyline("short", {{5, 2}, {1, 2}}, false);  // faces -y, spans x in [1, 5]
  const auto physics = defaultPhysics();
  EXPECT_FALSE(physics.firstEcho(world, sensorAt(0, 0, 90)));  // foot (0, 2) is off the face
  ASSERT_TRUE(physics.firstEcho(world, sensorAt(1.5, 0, 90)));
  EXPECT_NEAR(physics.firstEcho(world, sensorAt(1.5, 0, 90))->range, 2.0, 1e-12);
  EXPECT_FALSE(physics.firstEcho(world, sensorAt(1.5, 4, -90)));  // behind the face
}

TEST(SimCornerEcho, ConcaveCornerReturnsTheVertexRangeAcrossAWideHeadingSweep)
{
  // Two 0.3 m faces meeting at the origin, fronts facing +x and +y: a concave corner. The
  // transducer sits on the bisector 3 m away. The faces' feet of perpendicular fall off the
  // short faces and their free ends lie beyond the edge reach (2.5 m), so only the corner can
  // answer, at exactly 3 m, over the corner lobe (23.7 deg at 3 m).
  World world;
  world.addPolyline("corner", {{0, 0.3}, {0, 0}, {0.3, 0}}, false);
  ASSERT_EQ(world.pointReflectors().front().kind, ReflectorKind::ConcaveCorner);
  const auto physics = defaultPhysics();
  const double d = 3.0 / std::sqrt(2.0);
  const double lobe = predictedLobeDeg(PhysicsOptions{}.concaveCornerMaxRange, 3.0);
  for (double offAxisDeg = -20.0; offAxisDeg <= 20.0; offAxisDeg += 2.5)
  {
    const auto echo = physics.firstEcho(world, sensorAt(d, d, 225.0 + offAxisDeg));
    ASSERT_TRUE(echo) << "off axis " << offAxisDeg;
    EXPECT_EQ(echo->source, EchoSource::ConcaveCorner);
    EXPECT_NEAR(echo->range, 3.0, 1e-12);
  }
  EXPECT_FALSE(physics.firstEcho(world, sensorAt(d, d, 225.0 + lobe + 1.0)));
  // From behind both faces the corner is no retro-reflector.
  EXPECT_FALSE(physics.firstEcho(world, sensorAt(-d, -d, 45.0)));
}

TEST(SimPoleEcho, ThinPoleAnswersOnlyNearTheAxisAtItsSurfaceDistance)
{
  World world;
  world.addPole({"pole", {2, 0}, 0.05});
  const auto physics = defaultPhysics();
  // Pole lobe at 1.95 m: 10 deg * sqrt(2 ln(3 / 1.95)) = 9.3 deg, a third of a wall's.
  const double lobe = predictedLobeDeg(PhysicsOptions{}.poleMaxRange, 1.95);
  EXPECT_NEAR(lobe, 9.28, 0.01);
  const auto onAxis = physics.firstEcho(world, sensorAt(0, 0, 0));
  ASSERT_TRUE(onAxis);
  EXPECT_EQ(onAxis->source, EchoSource::Pole);
  EXPECT_NEAR(onAxis->range, 1.95, 1e-12);  // centre distance minus radius
  EXPECT_TRUE(physics.firstEcho(world, sensorAt(0, 0, lobe - 0.5)));
  EXPECT_FALSE(physics.firstEcho(world, sensorAt(0, 0, lobe + 0.5)));
  EXPECT_FALSE(physics.firstEcho(world, sensorAt(0, 0, 22.5)));  // the neighbour sonar
  // Beyond the pole's reach (3 m on axis for a 5 cm pole) it is silent even on the axis.
  EXPECT_FALSE(physics.firstEcho(world, sensorAt(-1.5, 0, 0)));
}

TEST(SimOcclusion, ReflectorBehindAFaceIsNotSeen)
{
  // A pole 2 m ahead; a long screen crosses the beam at 45 deg in between. The screen itself
  // stays silent (its normal is 45 deg off the axis, outside the wall lobe; its ends lie far
  // off the axis), so the only thing it can do is block.
  World open;
  open.addPole({"pole", {2, 0}, 0.05});
  const auto physics = defaultPhysics();
  ASSERT_TRUE(physics.firstEcho(open, sensorAt(0, 0, 0)));

  World screened = open;
  const double h = 3.0 / std::sqrt(2.0);
  screened.addPolyline("screen", {{1 - h, -h}, {1 + h, h}}, false);
  ASSERT_GT(screened.walls()[0].signedDistance({0, 0}), 0.0);  // the sensor is in front
  EXPECT_FALSE(physics.firstEcho(screened, sensorAt(0, 0, 0)));
}

TEST(SimFirstEcho, NearestDetectedReflectorWinsAndBlankingMasksTheVeryNear)
{
  World world = wallAtYTwo();
  world.addPole({"near", {0, 1.0}, 0.03});
  const auto physics = defaultPhysics();
  const auto echo = physics.firstEcho(world, sensorAt(0, 0, 90));
  ASSERT_TRUE(echo);
  EXPECT_EQ(echo->source, EchoSource::Pole);
  EXPECT_NEAR(echo->range, 0.97, 1e-12);
  // A pole 0.10 m away, 24 deg off the axis (inside its 26 deg lobe at that range), lies within
  // the 0.15 m blanking range: masked, so the wall behind answers (the pole's shadow does not
  // cover the perpendicular path, which passes 5 cm beside it). Without blanking it would win.
  World blanked = wallAtYTwo();
  blanked.addPole({"touching", {0.05, 0.11}, 0.02});
  const auto masked = physics.firstEcho(blanked, sensorAt(0, 0, 90));
  ASSERT_TRUE(masked);
  EXPECT_EQ(masked->source, EchoSource::Wall);
  const auto unblanked = SonarPhysics(PhysicsOptions{}, 0.0, kMaxRange).firstEcho(blanked, sensorAt(0, 0, 90));
  ASSERT_TRUE(unblanked);
  EXPECT_EQ(unblanked->source, EchoSource::Pole);
}

TEST(SimNoEcho, ReportsTheConfiguredValue)
{
  const World world = wallAtYTwo();
  PhysicsOptions quiet;  // every random error source off
  quiet.dropoutProbability = quiet.crosstalkProbability = quiet.ghostProbability = 0;
  const SonarPhysics zero(quiet, kMinRange, kMaxRange);
  quiet.noEcho = NoEchoConvention::MaxRange;
  const SonarPhysics maxRange(quiet, kMinRange, kMaxRange);
  Rng rng(7);
  const Pose2 awayFromTheWall = sensorAt(0, 0, -90);
  EXPECT_FALSE(zero.firstEcho(world, awayFromTheWall));
  const auto reading = zero.echoRange(world, awayFromTheWall, rng);
  EXPECT_FALSE(reading);
  EXPECT_EQ(zero.reportedValue(reading), 0.0);
  EXPECT_EQ(maxRange.reportedValue(maxRange.echoRange(world, awayFromTheWall, rng)), kMaxRange);
  EXPECT_EQ(zero.reportedValue(1.25), 1.25);
}

TEST(SimErrorModel, SpeedOfSoundDriftsAboutPointSeventeenPercentPerDegree)
{
  PhysicsOptions warm;
  warm.airTemperatureC = warm.calibrationTemperatureC + 1.0;
  const SonarPhysics physics(warm, kMinRange, kMaxRange);
  // c = 331.3 sqrt(1 + T / 273.15): dc/c = 1 / (2 (273.15 + T)) = 0.171 % per degree at 20 C.
  // Warmer air carries sound faster, so the echo comes back early and reads short.
  EXPECT_NEAR(1.0 - physics.speedOfSoundFactor(), 0.00170, 0.00002);
}

TEST(SimErrorModel, RangeNoiseHasTheConfiguredSpread)
{
  World world = wallAtYTwo();
  PhysicsOptions noisy;
  noisy.dropoutProbability = noisy.crosstalkProbability = noisy.ghostProbability = 0;
  const SonarPhysics physics(noisy, kMinRange, kMaxRange);
  Rng rng(11);
  double sum = 0, sumSquares = 0;
  const int n = 4000;
  for (int i = 0; i < n; ++i)
  {
    const double r = *physics.echoRange(world, sensorAt(0, 0, 90), rng);
    sum += r;
    sumSquares += r * r;
  }
  const double mean = sum / n, sd = std::sqrt(sumSquares / n - mean * mean);
  // Expected sd = hypot(0.002, 0.005 * 2) = 10.2 mm; 4000 samples give it within about 2 %.
  EXPECT_NEAR(sd, std::hypot(noisy.rangeNoiseFloor, noisy.rangeNoiseFraction * 2.0), 0.0006);
  EXPECT_NEAR(mean, 2.0, 0.001);
}

TEST(SimErrorModel, DropoutsLoseTheConfiguredShareOfEchoes)
{
  const World world = wallAtYTwo();
  PhysicsOptions lossy;
  lossy.dropoutProbability = 0.2;
  lossy.crosstalkProbability = lossy.ghostProbability = 0;
  const SonarPhysics physics(lossy, kMinRange, kMaxRange);
  Rng rng(5);
  int lost = 0;
  const int n = 5000;
  for (int i = 0; i < n; ++i) lost += !physics.echoRange(world, sensorAt(0, 0, 90), rng);
  // Binomial(5000, 0.2): standard deviation 28 readings, i.e. 0.0057 of the share.
  EXPECT_NEAR(static_cast<double>(lost) / n, 0.2, 0.025);
}

TEST(SimErrorModel, CrosstalkOnlyEverShortensAReadingOrFillsASilence)
{
  // A stray echo shows only when it comes before the real one: readings never grow, and
  // sensors that heard nothing now report something inside the window.
  const World world = wallAtYTwo();
  PhysicsOptions chatty;
  chatty.crosstalkProbability = 1;
  chatty.dropoutProbability = chatty.ghostProbability = 0;
  chatty.rangeNoiseFraction = chatty.rangeNoiseFloor = 0;
  const SonarPhysics physics(chatty, kMinRange, kMaxRange);
  Rng rng(9);
  for (int i = 0; i < 200; ++i)
  {
    const auto facing = physics.echoRange(world, sensorAt(0, 0, 90), rng);
    ASSERT_TRUE(facing);
    EXPECT_GE(*facing, kMinRange);
    EXPECT_LE(*facing, 2.0);
    const auto silent = physics.echoRange(world, sensorAt(0, 0, -90), rng);
    ASSERT_TRUE(silent);
    EXPECT_LT(*silent, kMaxRange);
  }
}

TEST(SimErrorModel, SpecularMissesComeBackAsLongDoubleBounceGhosts)
{
  // A 45 deg mirror 1 m ahead sends the beam up to a wall 2 m above it: a 3 m ghost, longer
  // than anything really in front of the sensor.
  World world;
  world.addPolyline("mirror", {{0.5, -0.5}, {1.5, 0.5}}, false);
  world.addPolyline("ceiling", {{5, 2}, {-5, 2}}, false);
  const auto physics = defaultPhysics();
  ASSERT_GT(world.walls()[0].signedDistance({0, 0}), 0.0);
  EXPECT_FALSE(physics.firstEcho(world, sensorAt(0, 0, 0)));
  const auto ghost = physics.ghostPathRange(world, sensorAt(0, 0, 0));
  ASSERT_TRUE(ghost);
  EXPECT_NEAR(*ghost, 3.0, 1e-9);
  PhysicsOptions alwaysGhost;
  alwaysGhost.ghostProbability = 1;
  alwaysGhost.dropoutProbability = alwaysGhost.crosstalkProbability = 0;
  alwaysGhost.rangeNoiseFraction = alwaysGhost.rangeNoiseFloor = 0;
  Rng rng(3);
  EXPECT_NEAR(*SonarPhysics(alwaysGhost, kMinRange, kMaxRange).echoRange(world, sensorAt(0, 0, 0), rng),
              3.0, 1e-9);
}

}  // namespace sonarslam::sim
