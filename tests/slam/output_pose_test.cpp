// The navigation output pose (slam/output_pose.h): hand-computed cases of its bounded rates,
// its convergence once the corrections stop, and its reset.

#include <gtest/gtest.h>
#include <sonarslam/core/angle.h>
#include <sonarslam/slam/output_pose.h>

#include <cmath>
#include <random>
#include <vector>

using namespace sonarslam;
using namespace sonarslam::slam;

namespace
{
/// Only the rates a test sets; no reset within the tests' gaps.
OutputPoseSettings noRates()
{
  OutputPoseSettings s;
  s.correction = OutputCorrection::BoundedRate;
  s.maxCorrectionMPerM = s.maxCorrectionMPerS = 0;
  s.maxCorrectionDegPerM = s.maxCorrectionDegPerRad = s.maxCorrectionDegPerS = 0;
  s.absorbTravelM = s.absorbHeadingTravelM = 0;
  s.resetM = 1e3;
  s.resetDeg = 180;
  return s;
}

double distance(const Pose2& a, const Pose2& b) { return std::hypot(a.x - b.x, a.y - b.y); }

/// An output pose with these settings, started on the EKF's pose at the origin.
OutputPose startedAtOrigin(const OutputPoseSettings& s)
{
  OutputPose output(s);
  output.start(Pose2(0, 0, 0));
  return output;
}

/// Drives straight in 1 cm steps of 0.1 s from the origin while the EKF's pose is the
/// odometry's with its heading at `ekfHeadingDeg`: the output's heading gap (degrees) after
/// each of `steps` steps.
std::vector<double> headingGapsDrivingStraight(const OutputPoseSettings& s, double ekfHeadingDeg,
                                               int steps)
{
  OutputPose output = startedAtOrigin(s);
  Pose2 odometry(0, 0, 0);
  std::vector<double> gaps;
  for (int k = 1; k <= steps; ++k)
  {
    odometry = compose(odometry, Pose2(0.01, 0, 0));
    Pose2 ekf = odometry;
    ekf.phi = degToRad(ekfHeadingDeg);
    gaps.push_back(
        radToDeg(angleDifference(ekf.phi, output.step(Pose2(0.01, 0, 0), 0.1, ekf).pose.phi)));
  }
  return gaps;
}
}  // namespace

TEST(SlamOutputPose, AStepCorrectionIsAbsorbedOverItsSizeOverTheRateMetres)
{
  // The robot drives straight along x in 1 cm steps; at the first step after the start the
  // EKF's pose jumps 5 cm sideways and stays there relative to the odometry. At 1 cm per metre
  // the output closes the gap by 1e-4 m per step: 4 mm after 100 steps (1 m), closed after
  // 0.05 / 0.01 = 5 m = 500 steps, and then it is the EKF's pose.
  OutputPoseSettings s = noRates();
  s.maxCorrectionMPerM = 0.01;
  OutputPose output = startedAtOrigin(s);
  const double jump = 0.05;
  for (int k = 1; k <= 600; ++k)
  {
    const Pose2 ekf(0.01 * k, jump, 0);
    const OutputPoseStep& out = output.step(Pose2(0.01, 0, 0), 0.1, ekf);
    EXPECT_FALSE(out.reset);
    EXPECT_NEAR(out.pose.x, 0.01 * k, 1e-12) << k;  // the gap is sideways: x is the odometry's
    const double expectedGap = std::max(0.0, jump - 1e-4 * k);
    EXPECT_NEAR(ekf.y - out.pose.y, expectedGap, 1e-12) << "step " << k;
    if (k == 100) { EXPECT_NEAR(ekf.y - out.pose.y, 0.04, 1e-12); }
  }
  EXPECT_EQ(output.resets(), 0u);
}

TEST(SlamOutputPose, AHeadingStepIsAbsorbedPerMetreAndPerRadianTurned)
{
  // Driving: a 2-degree heading jump at 1 degree per metre is closed after 2 m (200 steps of
  // 1 cm), 1 degree after 1 m.
  {
    OutputPoseSettings s = noRates();
    s.maxCorrectionDegPerM = 1.0;
    const std::vector<double> gaps = headingGapsDrivingStraight(s, 2.0, 250);
    for (int k = 1; k <= 250; ++k)
      EXPECT_NEAR(gaps[k - 1], std::max(0.0, 2.0 - 0.01 * k), 1e-9) << "step " << k;
  }
  // Turning in place (0.01 rad a step): 0.5 degrees at 1 degree per radian are closed after
  // 0.5 rad of turning, 50 steps; the position does not move (no position rate, no travel).
  {
    OutputPoseSettings s = noRates();
    s.maxCorrectionDegPerRad = 1.0;
    OutputPose output(s);
    output.start(Pose2(1, 2, 0));
    for (int k = 1; k <= 60; ++k)
    {
      const Pose2 ekf(1, 2, 0.01 * k - degToRad(0.5));
      const OutputPoseStep& out = output.step(Pose2(0, 0, 0.01), 0.1, ekf);
      EXPECT_NEAR(radToDeg(angleDifference(out.pose.phi, ekf.phi)), std::max(0.0, 0.5 - 0.01 * k),
                  1e-9)
          << k;
      EXPECT_DOUBLE_EQ(out.pose.x, 1);
      EXPECT_DOUBLE_EQ(out.pose.y, 2);
    }
  }
}

TEST(SlamOutputPose, AStandingRobotConvergesAtThePerSecondRates)
{
  // No motion, 0.1 s steps: 1 cm at 1 mm/s takes 10 s (100 steps); 0.2 degrees at 0.01
  // degrees/s takes 20 s (200 steps).
  OutputPoseSettings s = noRates();
  s.maxCorrectionMPerS = 0.001;
  s.maxCorrectionDegPerS = 0.01;
  OutputPose output = startedAtOrigin(s);
  const Pose2 ekf(0.006, -0.008, degToRad(0.2));  // a 1 cm gap
  for (int k = 1; k <= 250; ++k)
  {
    const Pose2 out = output.step(Pose2(0, 0, 0), 0.1, ekf).pose;
    EXPECT_NEAR(distance(out, ekf), std::max(0.0, 0.01 - 1e-4 * k), 1e-12) << k;
    EXPECT_NEAR(radToDeg(angleDifference(ekf.phi, out.phi)), std::max(0.0, 0.2 - 0.001 * k), 1e-9)
        << k;
  }
  // A step back in time moves nothing (dt counts as 0).
  OutputPose back(s);
  back.start(Pose2(0, 0, 0));
  EXPECT_EQ(distance(back.step(Pose2(0, 0, 0), -1.0, ekf).pose, Pose2(0, 0, 0)), 0.0);
}

TEST(SlamOutputPose, NeverMovesMoreThanTheBoundsBeyondTheOdometry)
{
  // A jittery EKF pose (centimetre and degree noise) around a driven and turning path: at every
  // step the output differs from its own dead reckoning (last output + the increment) by at
  // most the bounds for that step's travel, turn and time, and the position moves along the gap.
  OutputPoseSettings s = noRates();
  s.maxCorrectionMPerM = 0.002;
  s.maxCorrectionMPerS = 0.0001;
  s.maxCorrectionDegPerM = 0.5;
  s.maxCorrectionDegPerRad = 2.0;
  s.maxCorrectionDegPerS = 0.01;
  OutputPose output(s);
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 1.0);
  Pose2 truth(0, 0, 0);
  Pose2 last = output.start(truth).pose;
  for (int k = 1; k <= 2000; ++k)
  {
    const Pose2 increment(0.01 + 0.005 * std::sin(0.01 * k), 0.001 * noise(rng),
                          0.02 * std::sin(0.003 * k));
    const double dt = 0.1;
    truth = compose(truth, increment);
    const Pose2 ekf(truth.x + 0.01 * noise(rng), truth.y + 0.01 * noise(rng),
                    truth.phi + degToRad(noise(rng)));
    const Pose2 reckoned = compose(last, increment);
    const Pose2 out = output.step(increment, dt, ekf).pose;
    const double travel = std::hypot(increment.x, increment.y);
    const double maxShift = s.maxCorrectionMPerM * travel + s.maxCorrectionMPerS * dt;
    const double maxTurn =
        degToRad(s.maxCorrectionDegPerM * travel +
                 s.maxCorrectionDegPerRad * std::abs(increment.phi) + s.maxCorrectionDegPerS * dt);
    EXPECT_LE(distance(out, reckoned), maxShift + 1e-12) << k;
    EXPECT_LE(std::abs(angleDifference(out.phi, reckoned.phi)), maxTurn + 1e-12) << k;
    // Along the gap: the shift is parallel to (ekf - reckoned), not past it.
    const double gx = ekf.x - reckoned.x, gy = ekf.y - reckoned.y;
    const double sx = out.x - reckoned.x, sy = out.y - reckoned.y;
    EXPECT_NEAR(gx * sy - gy * sx, 0.0, 1e-12) << k;
    EXPECT_GE(gx * sx + gy * sy, 0.0) << k;
    last = out;
  }
  EXPECT_EQ(output.resets(), 0u);
}

TEST(SlamOutputPose, ConvergesToTheEkfPoseOnceTheCorrectionsStop)
{
  // The EKF's estimate is the odometry moved by a fixed rigid correction (3 cm, 4 cm, 1.5
  // degrees: the map frame corrected once, then no more corrections) while the robot drives
  // a circle of 1 m radius. A heading gap makes the dead-reckoned position wander off too, so
  // the output reaches the EKF's pose only once the heading gap is closed (1.5 degrees at 1
  // degree per metre and 1 per radian: within 1 m) and then the position gap (5 cm plus what
  // the heading gap added, at 1 cm per metre: within about 6 m); after 2 laps (12.6 m) it sits
  // on the EKF's pose.
  OutputPoseSettings s = noRates();
  s.maxCorrectionMPerM = 0.01;
  s.maxCorrectionDegPerM = 1.0;
  s.maxCorrectionDegPerRad = 1.0;
  OutputPose output(s);
  const Pose2 correction(0.03, 0.04, degToRad(1.5));
  Pose2 odometry(0, 0, 0);
  output.start(odometry);
  const Pose2 increment(0.01, 0, 0.01);  // 1 cm along a circle of 1 m radius
  Pose2 ekf;
  double firstGap = 0;
  for (int k = 1; k <= 1257; ++k)
  {
    odometry = compose(odometry, increment);
    ekf = compose(correction, odometry);
    const Pose2 out = output.step(increment, 0.1, ekf).pose;
    if (k == 1) firstGap = distance(out, ekf);
  }
  EXPECT_GT(firstGap, 0.04);
  EXPECT_LT(distance(output.last().pose, ekf), 1e-9);
  EXPECT_LT(std::abs(angleDifference(output.last().pose.phi, ekf.phi)), 1e-12);
  EXPECT_EQ(output.resets(), 0u);
}

TEST(SlamOutputPose, AGapBeyondTheDeadBandDecaysOverTheAbsorptionTravel)
{
  // Driving straight in 1 cm steps, the EKF's pose jumps 0.3 m sideways. With no fixed rate, a
  // 0.1 m dead band and 10 m of absorption travel, each step closes 0.01 / 10 of the excess
  // over the dead band: after k steps the gap is 0.1 + 0.2 x 0.999^k (after 10 m 0.1 + 0.2 x
  // 0.36770 = 0.17354), and it never goes below the dead band.
  OutputPoseSettings s = noRates();
  s.absorbTravelM = 10.0;
  s.absorbDeadbandM = 0.1;
  s.resetM = 0.5;
  OutputPose output = startedAtOrigin(s);
  for (int k = 1; k <= 3000; ++k)
  {
    const Pose2 ekf(0.01 * k, 0.3, 0);
    const OutputPoseStep& out = output.step(Pose2(0.01, 0, 0), 0.1, ekf);
    EXPECT_NEAR(ekf.y - out.pose.y, 0.1 + 0.2 * std::pow(0.999, k), 1e-12) << "step " << k;
    EXPECT_NEAR(out.pose.x, 0.01 * k, 1e-9);  // sums of 1 cm steps
    if (k == 1000) { EXPECT_NEAR(ekf.y - out.pose.y, 0.17354, 1e-5); }
  }
  EXPECT_GE(0.3 - output.last().pose.y, 0.1);  // the dead band stays: no fixed rate closes it
  // The EKF then drifts away sideways by 0.1 mm per 1 cm step (1 cm/m, a filter pulling the
  // pose back over metres of drift): the gap settles where the decay takes the drift in,
  // excess x 0.01 / 10 = 1e-4 per step, 0.1 + 0.1 = 0.2 m, below the 0.5 m reset, which any
  // fixed rate below 1 cm/m would reach.
  double drift = 0.3;
  for (int k = 3001; k <= 9000; ++k)
  {
    drift += 1e-4;
    const Pose2 ekf(0.01 * k, drift, 0);
    EXPECT_FALSE(output.step(Pose2(0.01, 0, 0), 0.1, ekf).reset) << k;
  }
  EXPECT_NEAR(drift - output.last().pose.y, 0.2, 1e-3);
  EXPECT_EQ(output.resets(), 0u);
}

TEST(SlamOutputPose, AHeadingGapBeyondItsDeadBandDecaysOverTheHeadingAbsorptionTravel)
{
  // A 5-degree heading jump, dead band 1 degree, 2 m of heading absorption, 1 cm steps: the
  // excess shrinks by 0.01 / 2 a step, 4 x 0.995^k degrees; the position absorption is off.
  OutputPoseSettings s = noRates();
  s.absorbHeadingTravelM = 2.0;
  s.absorbDeadbandDeg = 1.0;
  const std::vector<double> gaps = headingGapsDrivingStraight(s, 5.0, 1000);
  for (int k = 1; k <= 1000; ++k)
    EXPECT_NEAR(gaps[k - 1], 1.0 + 4.0 * std::pow(0.995, k), 1e-9) << "step " << k;
}

TEST(SlamOutputPose, AGapAtAThresholdResetsOntoTheEkfPoseAndIsCounted)
{
  OutputPoseSettings s = noRates();
  s.maxCorrectionMPerM = 0.001;
  s.resetM = 0.5;
  s.resetDeg = 10;
  OutputPose output = startedAtOrigin(s);
  // 0.49 m: crept towards (1 cm of travel moves it 1e-5 m).
  OutputPoseStep out = output.step(Pose2(0.01, 0, 0), 0.1, Pose2(0.01, 0.49, 0));
  EXPECT_FALSE(out.reset);
  EXPECT_NEAR(out.pose.y, 1e-5, 1e-15);
  // Just over 0.5 m: jumps onto the EKF's pose.
  out = output.step(Pose2(0.01, 0, 0), 0.1, Pose2(0.02, 0.5 + 2e-5, 0));
  EXPECT_TRUE(out.reset);
  EXPECT_EQ(out.pose.x, 0.02);
  EXPECT_EQ(out.pose.y, 0.5 + 2e-5);
  EXPECT_EQ(output.resets(), 1u);
  // A heading gap just over 10 degrees does too.
  out = output.step(Pose2(0, 0, 0), 0.1, Pose2(0.02, 0.5 + 2e-5, degToRad(10.001)));
  EXPECT_TRUE(out.reset);
  EXPECT_DOUBLE_EQ(out.pose.phi, degToRad(10.001));
  EXPECT_EQ(output.resets(), 2u);
  // Just under the heading threshold (9.99 degrees): crept towards, no reset.
  const Pose2 before = out.pose;
  out = output.step(Pose2(0, 0, 0), 0.1, Pose2(before.x, before.y, before.phi + degToRad(9.99)));
  EXPECT_FALSE(out.reset);
  EXPECT_EQ(out.pose.phi, before.phi);  // no heading rate set: nothing moves
  EXPECT_EQ(output.resets(), 2u);
}

TEST(SlamOutputPose, ImmediateIsTheEkfPose)
{
  OutputPoseSettings s;
  s.correction = OutputCorrection::Immediate;
  OutputPose output = startedAtOrigin(s);
  const Pose2 ekf(0.3, -0.2, 0.1);
  const OutputPoseStep& out = output.step(Pose2(0.01, 0, 0), 0.1, ekf);
  EXPECT_EQ(out.pose.x, ekf.x);
  EXPECT_EQ(out.pose.y, ekf.y);
  EXPECT_EQ(out.pose.phi, ekf.phi);
  EXPECT_FALSE(out.reset);
}

namespace
{
/// Ten steps of `reported` increments while the EKF's pose (here the truth) moves by `actual`:
/// with use_turn_scale and the filter's `turnScaleError` and `headingDrift` the dead-reckoned
/// output must follow the truth exactly; without, its heading falls behind by `gapPerStep` a
/// step. No correction rates: the output is pure dead reckoning.
void expectDeadReckoningWithTheFiltersCalibration(const Pose2& reported, const Pose2& actual,
                                                 double turnScaleError, double headingDrift,
                                                 double gapPerStep)
{
  OutputPoseSettings s = noRates();
  s.useTurnScale = true;
  OutputPose output(s);
  OutputPose raw(noRates());
  raw.start(Pose2(0, 0, 0));
  output.start(Pose2(0, 0, 0));
  Pose2 truth(0, 0, 0);
  for (int k = 1; k <= 10; ++k)
  {
    truth = compose(truth, actual);
    const Pose2 out = output.step(reported, 0.1, truth, turnScaleError, headingDrift).pose;
    EXPECT_NEAR(distance(out, truth), 0.0, 1e-12) << k;
    EXPECT_NEAR(angleDifference(out.phi, truth.phi), 0.0, 1e-12) << k;
    const Pose2 rawPose = raw.step(reported, 0.1, truth, turnScaleError, headingDrift).pose;
    EXPECT_NEAR(angleDifference(rawPose.phi, truth.phi), gapPerStep * k, 1e-12) << k;
  }
}
}  // namespace

TEST(SlamOutputPose, DeadReckonsWithTheFiltersTurnScale)
{
  // A reported turn of 0.1 rad with a turn-scale error of -0.005 turns the output by 0.0995
  // rad; without use_turn_scale the turn is the reported one, 0.0005 rad a step too much.
  expectDeadReckoningWithTheFiltersCalibration(Pose2(0.05, 0, 0.1), Pose2(0.05, 0, 0.0995), -0.005,
                                               0.0, 0.0005);
}

TEST(SlamOutputPose, DeadReckonsWithTheFiltersHeadingDrift)
{
  // A straight drive of 0.2 m a step reported with no turn, the filter's heading drift 0.002
  // rad/m: each step turns the output by 0.2 x 0.002 = 0.0004 rad (the turn scale, 0.01 here,
  // scales the reported turn of 0 and adds nothing); without, the heading stays 0, 0.0004 rad a
  // step short.
  expectDeadReckoningWithTheFiltersCalibration(Pose2(0.2, 0, 0), Pose2(0.2, 0, 0.0004), 0.01,
                                               0.002, -0.0004);
}

TEST(SlamOutputPose, AStepBeforeTheStartIsALogicError)
{
  OutputPose output;
  EXPECT_FALSE(output.started());
  EXPECT_THROW(output.step(Pose2(0, 0, 0), 0.1, Pose2(0, 0, 0)), std::logic_error);
  EXPECT_THROW(output.last(), std::logic_error);
}
