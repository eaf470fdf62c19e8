#include <sonarslam/core/angle.h>
#include "report/trajectory_error.h"

#include <gtest/gtest.h>

using namespace sonarslam;
using namespace sonarslam::report;

// Halfway between (0,0, 170 deg) and (1,2, -170 deg) the position is the midpoint and the
// heading is 180 deg: the short way round (20 deg through +-180), not the long way (through 0).
TEST(ReportTrajectoryError, TruthIsInterpolatedAlongTheShorterArc)
{
  const std::vector<results::StampedPose> truth{{0.0, Pose2(0, 0, degToRad(170))},
                                           {1.0, Pose2(1, 2, degToRad(-170))}};
  const auto mid = truthAt(truth, 0.5);
  ASSERT_TRUE(mid);
  EXPECT_DOUBLE_EQ(mid->x, 0.5);
  EXPECT_DOUBLE_EQ(mid->y, 1.0);
  EXPECT_NEAR(std::abs(mid->phi), kPi, 1e-12);
  EXPECT_FALSE(truthAt(truth, -0.1));  // outside the truth's time span: no value
  EXPECT_FALSE(truthAt(truth, 1.1));
  EXPECT_DOUBLE_EQ(truthAt(truth, 1.0)->x, 1.0);
}

// Estimate (0.6, 0.9, 179 deg) at t = 0.5 against the interpolated truth (0.5, 1, 180 deg):
// error (0.1, -0.1, -1 deg); the estimate at t = 2 lies beyond the truth and is skipped.
TEST(ReportTrajectoryError, ErrorsAreEstimateMinusTruthWithWrappedHeading)
{
  const std::vector<results::StampedPose> truth{{0.0, Pose2(0, 0, degToRad(170))},
                                           {1.0, Pose2(1, 2, degToRad(-170))}};
  const std::vector<results::StampedPose> estimate{{0.5, Pose2(0.6, 0.9, degToRad(179))},
                                              {2.0, Pose2(5, 5, 0)}};
  const auto errors = trajectoryErrors(estimate, truth);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NEAR(errors[0].dx, 0.1, 1e-12);
  EXPECT_NEAR(errors[0].dy, -0.1, 1e-12);
  EXPECT_NEAR(radToDeg(errors[0].dtheta), -1.0, 1e-9);
}
