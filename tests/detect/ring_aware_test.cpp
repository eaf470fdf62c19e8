// The auto window of TBF ([tbf] window_size = auto) and the per-step fresh-echo share the
// tentative list's auto settings count, on hand-built rings: a 16- and a 24-ring that fire at
// once, the Pioneer's 8 front sonars behind a driver that repeats values between pings.

#include <sonarslam/core/angle.h>
#include <sonarslam/core/sonar_ring.h>
#include <sonarslam/core/sonar_scan.h>
#include <sonarslam/detect/feature_detector.h>
#include <sonarslam/detect/tbf_options.h>

#include "synthetic_scans.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <memory>

using namespace sonarslam;
using namespace sonarslam::detect;

namespace
{
/// Runs `steps` steps of a robot driving along x by `stepLength` per step through a default
/// FeatureDetector (every setting auto). `value(step, sensor)` is the published value; the
/// detector sees a value equal to the previous one as a driver's repeat.
struct Drive
{
  std::size_t windowSlots = 0;
  double meanShare = 0;  ///< Of StepFeatures::freshEchoShare over the steps.
  double minShare = 1;
};
Drive drive(const std::shared_ptr<const SonarRing>& ring, int steps, double stepLength,
            const std::function<std::optional<double>(int, std::size_t)>& value,
            DetectorOptions options = {})
{
  FeatureDetector detector(options);
  Drive result;
  for (int k = 0; k < steps; ++k)
  {
    Step step;
    step.index = std::size_t(k);
    step.time = 0.1 * k;
    step.odometry = Pose2(stepLength * k, 0, 0);
    step.scan = SonarScan{ring, std::vector<std::optional<double>>(ring->size())};
    for (std::size_t i = 0; i < ring->size(); ++i) step.scan.ranges[i] = value(k, i);
    const StepFeatures f = detector.process(step);
    result.windowSlots = f.windowSlots;
    result.meanShare += f.freshEchoShare;
    result.minShare = std::min(result.minShare, f.freshEchoShare);
  }
  result.meanShare /= steps;
  return result;
}

/// A new value at every step: 2 m plus a millimetre per step and sensor (never repeated).
std::optional<double> alwaysFresh(int k, std::size_t i) { return 2.0 + 0.001 * k + 0.0001 * i; }
}  // namespace

TEST(DetectRingAware, WindowSlotsRule)
{
  // ceil-free: readings / share to the nearest whole number.
  EXPECT_EQ(windowSlotsFor(10, 1.0), 10);        // every slot brings every sonar: the paper's
  EXPECT_EQ(windowSlotsFor(10, 0.5), 20);        // every other slot
  EXPECT_EQ(windowSlotsFor(10, 1.0 / 3.0), 30);  // every third slot
  EXPECT_EQ(windowSlotsFor(10, 0.999), 10);      // one repeated echo in a thousand changes nothing
  EXPECT_EQ(windowSlotsFor(10, 0.0), 10);        // nothing measured: the full-ring window
  EXPECT_EQ(windowSlotsFor(10, 1e-5), 1000);     // capped at window_size's largest value
}

TEST(DetectRingAware, RingsThatFireAtOnceKeepThePapersWindow)
{
  // 16 and 24 sonars, every echo new at every step, 6 cm per step (each step starts a slot):
  // every slot holds a fresh arc of every echoing sonar, so 10 slots hold 10 per sonar.
  for (int count : {16, 24})
  {
    const Drive d = drive(synthetic::uniformRing(count), 60, 0.06, alwaysFresh);
    EXPECT_EQ(d.windowSlots, 10u) << count << " sonars";
    EXPECT_EQ(d.minShare, 1.0) << count << " sonars";  // every step a full ring's look
  }
}

TEST(DetectRingAware, SonarsThatHearNothingDoNotWidenTheWindow)
{
  // A 16-ring whose odd sonars face open space: their "no echo" repeats at every step, which
  // says nothing about how often they ping; the echoing half is always fresh: 10 slots.
  const Drive d = drive(synthetic::uniformRing(16), 60, 0.06, [](int k, std::size_t i) {
    return i % 2 ? std::nullopt : alwaysFresh(k, i);
  });
  EXPECT_EQ(d.windowSlots, 10u);
  EXPECT_EQ(d.minShare, 1.0);
}

TEST(DetectRingAware, RepeatingDriverWidensTheWindowByItsRepeats)
{
  // The Pioneer's 8 front sonars, each pinging every third publish (sensor i at steps k with
  // (k + i) % 3 == 0) and the driver repeating its last value in between. 301 steps of 6 cm,
  // one slot each: the first brings all 8 sonars fresh (nothing to repeat yet), the other 300
  // each sonar 100 times: share (8 + 800) / (8 * 301) = 0.3355, 10 / 0.3355 = 29.8 -> 30 slots.
  const auto repeating = [](int k, std::size_t i) -> std::optional<double> {
    const int lastPing = k - ((k + int(i)) % 3);  // the newest step <= k at which i pinged
    return 2.0 + 0.001 * std::max(lastPing, 0) + 0.0001 * i;
  };
  const Drive fast = drive(synthetic::pioneerFrontRing(), 301, 0.06, repeating);
  EXPECT_EQ(fast.windowSlots, 30u);
  // Per step a third of the echoes is new (the first step all): the tentative list's share.
  EXPECT_NEAR(fast.meanShare, 808.0 / 2408.0, 1e-12);

  // The same driver at 3 cm per step: a slot starts at every second step (6 cm > d'_t = 5 cm),
  // so two publishes share a slot and a sonar pinging every third step is fresh in two of
  // every three slots: 10 / (2/3) = 15 slots (the first slot's 8 fresh sonars: 15.0 still).
  const Drive slow = drive(synthetic::pioneerFrontRing(), 301, 0.03, repeating);
  EXPECT_EQ(slow.windowSlots, 15u);
}

TEST(DetectRingAware, ExplicitWindowSizeWins)
{
  DetectorOptions options;
  options.tbf.windowSize = 7;
  const auto repeating = [](int k, std::size_t i) -> std::optional<double> {
    return 2.0 + 0.001 * (k / 3) + 0.0001 * i;  // every value repeated twice
  };
  EXPECT_EQ(drive(synthetic::pioneerFrontRing(), 60, 0.06, repeating, options).windowSlots, 7u);
}
