#include <gtest/gtest.h>
#include <sonarslam/core/angle.h>

using namespace sonarslam;

TEST(Angle, WrapsIntoHalfOpenInterval)
{
  EXPECT_NEAR(wrapToPi(3.0 * kPi), kPi, 1e-12);    // +pi is inside (-pi, pi]
  EXPECT_NEAR(wrapToPi(-kPi), kPi, 1e-12);         // -pi maps to +pi
  EXPECT_NEAR(wrapToPi(degToRad(370.0)), degToRad(10.0), 1e-12);
  EXPECT_NEAR(angleDifference(degToRad(-170.0), degToRad(170.0)), degToRad(20.0), 1e-12);
}
