#include <sonarslam/core/angle.h>
#include "report/estimate_comparison.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace sonarslam;
using namespace sonarslam::report;

// Reference along x at 1 m/s; the estimate is 0.3 m left and 0.4 m ahead (0.5 m off) at every
// pose and 2 deg off in heading, except the last pose which is 1.2 m left (largest 1.2 m).
// RMS position: sqrt((2 x 0.25 + 1.44) / 3) = sqrt(0.64667); final |x| = 0, |y| = 1200 mm.
TEST(ReportEstimateComparison, TrajectoryDifferenceHandComputed)
{
  const std::vector<results::StampedPose> reference{
      {0, Pose2(0, 0, 0)}, {1, Pose2(1, 0, 0)}, {2, Pose2(2, 0, 0)}};
  const std::vector<results::StampedPose> estimate{{0, Pose2(0.4, 0.3, degToRad(2))},
                                              {1, Pose2(1.4, 0.3, degToRad(2))},
                                              {2, Pose2(2.0, 1.2, degToRad(2))},
                                              {5, Pose2(9, 9, 0)}};  // beyond the reference
  const auto d = compareTrajectories(estimate, reference);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->poses, 3u);
  EXPECT_NEAR(d->rmsPositionM, std::sqrt((0.25 + 0.25 + 1.44) / 3), 1e-12);
  EXPECT_NEAR(d->largestPositionM, 1.2, 1e-12);
  EXPECT_NEAR(d->rmsHeadingDeg, 2.0, 1e-9);
  EXPECT_NEAR(d->finalXMm, 0.0, 1e-9);
  EXPECT_NEAR(d->finalYMm, 1200.0, 1e-9);
  EXPECT_FALSE(compareTrajectories({{10, Pose2()}}, reference));
}

// (-0.0095, 1.577) and (0.0095, 1.577 - pi) are one line: zero difference. (0.0069, -1.566)
// is close to it in the flipped form (-0.0069, -1.566 + pi): offset -0.0095 + 0.0069 = -0.0026
// and angle 1.577 - (-1.566 + pi) = 0.0014 rad (the plain form would differ by about pi).
TEST(ReportEstimateComparison, LineDifferenceUsesTheCloserParameterisation)
{
  const auto same = lineDifference(-0.0095, 1.577, 0.0095, 1.577 - kPi);
  EXPECT_NEAR(same.offset, 0.0, 1e-12);
  EXPECT_NEAR(same.angle, 0.0, 1e-12);
  const auto close = lineDifference(-0.0095, 1.577, 0.0069, -1.566);
  EXPECT_NEAR(close.offset, -0.0026, 1e-12);
  EXPECT_NEAR(close.angle, 1.577 + 1.566 - kPi, 1e-12);
  const auto plain = lineDifference(2.0, 0.1, 1.9, 0.05);
  EXPECT_NEAR(plain.offset, 0.1, 1e-12);
  EXPECT_NEAR(plain.angle, 0.05, 1e-12);
}

// Points 0 (moved by (0.3, 0.4): 0.5 m) and 1 (not moved) pair: RMS sqrt(0.25 / 2). Line 2
// pairs with a 0.02 m, 1 deg difference. Id 3 is a point in one map and a line in the other,
// id 4 exists only in b: 2 + 1 landmarks unpaired.
TEST(ReportEstimateComparison, MapsPairByIdAndType)
{
  auto point = [](int id, double x, double y) {
    results::Landmark l;
    l.id = id;
    l.params = {x, y};
    return l;
  };
  auto line = [](int id, double rho, double alpha) {
    results::Landmark l;
    l.id = id;
    l.type = results::LandmarkType::Line;
    l.params = {rho, alpha};
    return l;
  };
  const std::vector<results::Landmark> a{point(0, 1, 1), point(1, 2, 2), line(2, 3, 0.5), point(3, 0, 0)};
  const std::vector<results::Landmark> b{point(0, 1.3, 1.4), point(1, 2, 2),
                                   line(2, 2.98, 0.5 - degToRad(1)), line(3, 1, 0), point(4, 5, 5)};
  const MapDifference d = compareMaps(a, b);
  EXPECT_EQ(d.pairedPoints, 2u);
  EXPECT_EQ(d.pairedLines, 1u);
  EXPECT_EQ(d.unpaired, 3u);
  EXPECT_NEAR(d.rmsPointDistanceM, std::sqrt(0.25 / 2), 1e-12);
  EXPECT_NEAR(d.rmsLineOffsetM, 0.02, 1e-12);
  EXPECT_NEAR(d.rmsLineAngleDeg, 1.0, 1e-9);
}
