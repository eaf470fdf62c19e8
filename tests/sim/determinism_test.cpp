// Same seed, same run bit for bit; another seed, another run.
#include <sonarslam/sim/scenario.h>
#include <sonarslam/sim/simulate.h>

#include <gtest/gtest.h>

#include <cstring>

namespace sonarslam::sim
{
namespace
{
const std::string kPoles = std::string(SONARSLAM_SOURCE_DIR) + "/datasets/scenarios/poles.ini";

bool bitwiseEqual(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

bool samePose(const Pose2& a, const Pose2& b)
{
  return bitwiseEqual(a.x, b.x) && bitwiseEqual(a.y, b.y) && bitwiseEqual(a.phi, b.phi);
}

/// Index of the first step where the runs differ in anything, or the length when identical.
std::size_t firstDifference(const std::vector<Step>& a, const std::vector<Step>& b)
{
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i)
  {
    if (a[i].index != b[i].index || !bitwiseEqual(a[i].time, b[i].time) ||
        !samePose(a[i].odometry, b[i].odometry) || !samePose(*a[i].truth, *b[i].truth) ||
        a[i].scan.ranges.size() != b[i].scan.ranges.size())
      return i;
    for (std::size_t s = 0; s < a[i].scan.ranges.size(); ++s)
    {
      const auto &ra = a[i].scan.ranges[s], &rb = b[i].scan.ranges[s];
      if (ra.has_value() != rb.has_value() || (ra && !bitwiseEqual(*ra, *rb))) return i;
    }
  }
  return a.size() == b.size() ? a.size() : std::min(a.size(), b.size());
}
}  // namespace

TEST(SimDeterminism, SameSeedGivesIdenticalSteps)
{
  const auto scenario = Scenario::fromFile(kPoles);
  const auto first = simulate(scenario, 42);
  const auto second = simulate(Scenario::fromFile(kPoles), 42);
  ASSERT_EQ(first.size(), 565u);
  EXPECT_EQ(firstDifference(first, second), first.size());
}

TEST(SimDeterminism, DifferentSeedsGiveDifferentReadingsAndOdometry)
{
  const auto scenario = Scenario::fromFile(kPoles);
  const auto a = simulate(scenario, 1), b = simulate(scenario, 2);
  std::size_t differentRanges = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t s = 0; s < a[i].scan.ranges.size(); ++s)
      differentRanges += a[i].scan.ranges[s] != b[i].scan.ranges[s];
  // Range noise is continuous: nearly every echo differs between seeds.
  EXPECT_GT(differentRanges, a.size());
  EXPECT_FALSE(samePose(a.back().odometry, b.back().odometry));
  // The truth does not depend on the seed.
  EXPECT_TRUE(samePose(*a.back().truth, *b.back().truth));
}

TEST(SimDeterminism, StepsCarryTheRingTimesAndTruth)
{
  const auto scenario = Scenario::fromFile(kPoles);
  const auto steps = simulate(scenario, scenario.defaultSeed());
  ASSERT_FALSE(steps.empty());
  EXPECT_EQ(steps.front().time, scenario.startTime());
  // Times are seconds since the epoch in a double: about 0.24 microseconds resolution in 2023.
  EXPECT_NEAR(steps[1].time - steps[0].time, 0.1, 1e-6);
  EXPECT_EQ(steps.front().scan.ring, scenario.ring());
  EXPECT_TRUE(samePose(steps.front().odometry, *steps.front().truth));
  std::size_t echoes = 0;
  for (const auto& step : steps) echoes += step.scan.echoCount();
  // A closed room: most of the 16 sonars hear a wall or corner; some miss (oblique walls).
  EXPECT_GT(echoes, steps.size() * 16 / 3);
  EXPECT_LT(echoes, steps.size() * 16);
}

}  // namespace sonarslam::sim
