#include <gtest/gtest.h>
#include <sonarslam/core/angle.h>
#include <sonarslam/core/sonar_ring.h>

#include <set>

using namespace sonarslam;

namespace
{
/// The Pioneer P3-DX ring (ARIA p3dx.p, DESIGN.md section 4): id, x mm, y mm, heading deg.
SonarRing pioneerRing()
{
  const double table[16][4] = {{0, 69, 136, 90},      {1, 114, 119, 50},    {2, 148, 78, 30},
                               {3, 166, 27, 10},      {4, 166, -27, -10},   {5, 148, -78, -30},
                               {6, 114, -119, -50},   {7, 69, -136, -90},   {8, -157, -136, -90},
                               {9, -203, -119, -130}, {10, -237, -78, -150}, {11, -255, -27, -170},
                               {12, -255, 27, 170},   {13, -237, 78, 150},  {14, -203, 119, 130},
                               {15, -157, 136, 90}};
  std::vector<SonarSensor> sensors;
  for (const auto& row : table)
    sensors.push_back({static_cast<int>(row[0]),
                       Pose2(row[1] / 1000.0, row[2] / 1000.0, degToRad(row[3]))});
  return SonarRing(sensors, degToRad(22.5), 0.15, 4.335);
}

int idOf(const SonarRing& ring, std::optional<std::size_t> index)
{
  return index ? ring.sensor(*index).id : -1;
}
}  // namespace

TEST(SonarRing, PioneerNeighboursFollowHeadingsNotIds)
{
  const SonarRing ring = pioneerRing();
  auto ccwOf = [&](int id) { return idOf(ring, ring.counterClockwiseNeighbour(*ring.indexOfId(id))); };
  // Walking counter-clockwise around the robot: front ids count down (3 -> 2 -> 1 -> 0), then
  // 0 and 15 both face +90 degrees; 0 sits at the front (bearing 63 deg), 15 at the back
  // (bearing 139 deg), so 0 comes first. Then the rear ids count down too.
  EXPECT_EQ(ccwOf(4), 3);
  EXPECT_EQ(ccwOf(3), 2);
  EXPECT_EQ(ccwOf(1), 0);
  EXPECT_EQ(ccwOf(0), 15);
  EXPECT_EQ(ccwOf(15), 14);
  EXPECT_EQ(ccwOf(12), 11);  // 170 -> -170 across the back: a 20 degree gap
  EXPECT_EQ(ccwOf(9), 8);    // -130 -> -90: the rear side sensor at bearing -139 deg first
  EXPECT_EQ(ccwOf(8), 7);
  EXPECT_EQ(ccwOf(7), 6);
}

TEST(SonarRing, PioneerHasSixteenTripletsAroundTheClosedRing)
{
  const SonarRing ring = pioneerRing();
  // Every gap is at most 40 degrees (< 45 default), so every sensor has both neighbours.
  EXPECT_EQ(ring.adjacentTriplets().size(), 16u);
  std::set<std::size_t> middles;
  for (const auto& t : ring.adjacentTriplets()) middles.insert(t.middle);
  EXPECT_EQ(middles.size(), 16u);
}

TEST(SonarRing, OpenFrontRingHasNoNeighbourAcrossItsBack)
{
  std::vector<SonarSensor> sensors;
  const double headings[] = {-90, -37.5, -22.5, -7.5, 7.5, 22.5, 37.5, 90};
  for (int i = 0; i < 8; ++i) sensors.push_back({i + 1, Pose2(0.1, 0, degToRad(headings[i]))});
  const SonarRing ring(sensors, degToRad(15.0), 0.2, 5.0);
  // -90 -> -37.5 is a 52.5 degree gap and 90 -> -90 across the back is 180: both over 45.
  EXPECT_FALSE(ring.clockwiseNeighbour(*ring.indexOfId(1)));
  EXPECT_FALSE(ring.counterClockwiseNeighbour(*ring.indexOfId(8)));
  EXPECT_FALSE(ring.counterClockwiseNeighbour(*ring.indexOfId(1)));
  // Sensors 3..6 (-22.5 .. 22.5) have both neighbours; 2 and 7 have one only.
  EXPECT_EQ(ring.adjacentTriplets().size(), 4u);
}

TEST(SonarRing, RejectsDuplicateIdsAndBadBeams)
{
  std::vector<SonarSensor> twice = {{1, Pose2(0, 0, 0)}, {1, Pose2(0, 0, 1)}};
  EXPECT_THROW(SonarRing(twice, 0.3, 0.1, 5.0), std::invalid_argument);
  std::vector<SonarSensor> one = {{1, Pose2(0, 0, 0)}};
  EXPECT_THROW(SonarRing(one, 0.0, 0.1, 5.0), std::invalid_argument);
  EXPECT_THROW(SonarRing(one, 0.3, 5.0, 1.0), std::invalid_argument);
  EXPECT_THROW(SonarRing({}, 0.3, 0.1, 5.0), std::invalid_argument);
}
