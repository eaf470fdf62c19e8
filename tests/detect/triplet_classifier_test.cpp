// Similar adjacent triplets: a wall seen by three beams, a point seen by one.
#include <gtest/gtest.h>
#include <sonarslam/core/angle.h>
#include <sonarslam/detect/triplet_classifier.h>

#include <cmath>
#include <memory>
#include <stdexcept>

#include "synthetic_scans.h"

using namespace sonarslam;
using namespace sonarslam::detect;

TEST(DetectTripletClassifier, SimilarityToleranceGrowsWithRange)
{
  const RangeSimilarity similarity{0.10, 0.05};
  EXPECT_TRUE(similarity.similar(1.0, 1.1, 1.15));    // spread 0.15 <= 0.10 + 0.05
  EXPECT_FALSE(similarity.similar(1.0, 1.1, 1.16));   // spread 0.16 > 0.15
  EXPECT_TRUE(similarity.similar(4.0, 4.25, 4.3));    // spread 0.30 <= 0.10 + 0.20
}

TEST(DetectTripletClassifier, WallFacingSensorZeroFlagsItsTriplet)
{
  // Ring sensor 0 faces +x; a wall at x = 2 with a 25 degree lobe is read by sensors 15, 0
  // and 1 (headings -22.5, 0, 22.5) at 2 - 0.2 cos(22.5 deg) = 1.815 m and 1.8 m.
  const auto ring = synthetic::uniformRing();
  const SonarScan scan = synthetic::wallEchoScan(ring, Pose2(0, 0, 0), 2.0, 0.0);
  // (Ring indices follow headings from -180 degrees; the ids are the sensors' numbers.)
  const auto triplets = similarTriplets(scan, RangeSimilarity{});
  ASSERT_EQ(triplets.size(), 1u);
  EXPECT_EQ(ring->sensor(triplets[0].sensors.middle).id, 0);
  EXPECT_EQ(ring->sensor(triplets[0].sensors.clockwise).id, 15);
  EXPECT_EQ(ring->sensor(triplets[0].sensors.counterClockwise).id, 1);
  EXPECT_TRUE(triplets[0].middleIsShortest());
  const auto flagged = readingsInSimilarTriplets(scan, RangeSimilarity{});
  for (std::size_t i = 0; i < flagged.size(); ++i)
  {
    const int id = ring->sensor(i).id;
    EXPECT_EQ(flagged[i], id == 0 || id == 1 || id == 15) << "sensor " << id;
  }
}

TEST(DetectTripletClassifier, APointSeenByOneBeamIsNotFlagged)
{
  const auto ring = synthetic::uniformRing();
  const SonarScan scan = synthetic::pointEchoScan(ring, Pose2(0, 0, 0), {2.0, 0.1});
  EXPECT_TRUE(similarTriplets(scan, RangeSimilarity{}).empty());
  for (bool f : readingsInSimilarTriplets(scan, RangeSimilarity{})) EXPECT_FALSE(f);
}

TEST(DetectTripletClassifier, DissimilarRangesAreNoTriplet)
{
  const auto ring = synthetic::uniformRing();
  SonarScan scan{ring, std::vector<std::optional<double>>(ring->size())};
  scan.ranges[*ring->indexOfId(15)] = 1.0;
  scan.ranges[*ring->indexOfId(0)] = 1.0;
  scan.ranges[*ring->indexOfId(1)] = 1.5;  // 0.5 m longer: a different surface
  EXPECT_TRUE(similarTriplets(scan, RangeSimilarity{}).empty());
}

TEST(DetectTripletClassifier, MalformedScansAreRejected)
{
  const auto ring = synthetic::uniformRing();
  SonarScan wrongSize{ring, std::vector<std::optional<double>>(3)};
  EXPECT_THROW(similarTriplets(wrongSize, RangeSimilarity{}), std::invalid_argument);
  SonarScan noRing{nullptr, std::vector<std::optional<double>>(16)};
  EXPECT_THROW(readingsInSimilarTriplets(noRing, RangeSimilarity{}), std::invalid_argument);
}

namespace
{
/// The Pioneer P3-DX ring (DESIGN.md section 4): id, x, y, heading; 20 degree aperture.
std::shared_ptr<const SonarRing> pioneerRing()
{
  const double table[16][3] = {{69, 136, 90},    {114, 119, 50},   {148, 78, 30},
                               {166, 27, 10},    {166, -27, -10},  {148, -78, -30},
                               {114, -119, -50}, {69, -136, -90},  {-157, -136, -90},
                               {-203, -119, -130}, {-237, -78, -150}, {-255, -27, -170},
                               {-255, 27, 170},  {-237, 78, 150},  {-203, 119, 130},
                               {-157, 136, 90}};
  std::vector<SonarSensor> sensors;
  for (int id = 0; id < 16; ++id)
    sensors.push_back({id, Pose2(table[id][0] / 1000, table[id][1] / 1000,
                                 degToRad(table[id][2]))});
  return std::make_shared<const SonarRing>(sensors, degToRad(20.0), 0.17, 4.335);
}
}  // namespace

TEST(DetectTripletClassifier, ParallelPairOfAPioneerSideSeesAWallAlongTheRobot)
{
  // A wall along the robot 1 m to its left (y = 1): sonars 0 and 15 (both at 90 degrees,
  // y = 0.136) read 0.864 m; their neighbours at 50 and 130 degrees are 40 degrees off the
  // wall normal, beyond a 25 degree lobe: no triplet of three echoes exists.
  const auto ring = pioneerRing();
  const SonarScan scan = synthetic::wallEchoScan(ring, Pose2(0, 0, 0), 1.0, kPi / 2);
  EXPECT_TRUE(similarTriplets(scan, RangeSimilarity{}).empty());
  const auto paired = readingsInParallelPairs(scan, RangeSimilarity{}, degToRad(5.0));
  for (std::size_t i = 0; i < ring->size(); ++i)
  {
    const int id = ring->sensor(i).id;
    EXPECT_EQ(paired[i], id == 0 || id == 15) << "sensor " << id;
  }
  // The same pair reading 1.0 m and 1.25 m (two different reflectors: 0.25 m > 0.10 + 0.05)
  // is no pair.
  SonarScan apart{ring, std::vector<std::optional<double>>(ring->size())};
  apart.ranges[*ring->indexOfId(0)] = 1.0;
  apart.ranges[*ring->indexOfId(15)] = 1.25;
  for (bool p : readingsInParallelPairs(apart, RangeSimilarity{}, degToRad(5.0))) EXPECT_FALSE(p);
  // The uniform ring has no parallel neighbours: nothing is ever paired.
  const auto uniform = synthetic::uniformRing();
  for (bool p : readingsInParallelPairs(synthetic::wallEchoScan(uniform, Pose2(0, 0, 0), 2.0, 0.0),
                                        RangeSimilarity{}, degToRad(5.0)))
    EXPECT_FALSE(p);
}
