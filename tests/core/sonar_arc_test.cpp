#include <gtest/gtest.h>
#include <sonarslam/core/angle.h>
#include <sonarslam/core/sonar_arc.h>
#include <sonarslam/core/sonar_ring.h>

using namespace sonarslam;

TEST(SonarArc, BuiltFromRobotPoseSensorPoseAndRange)
{
  // A sensor 0.2 m ahead of the robot centre, facing 90 degrees to the left.
  const SonarRing ring({{0, Pose2(0.2, 0.0, degToRad(90.0))}}, degToRad(22.5), 0.1, 5.0);
  // Robot at (1, 2) facing +y: the sensor sits at (1, 2.2) and faces -x (180 degrees).
  const SonarArc arc = makeArc(Pose2(1.0, 2.0, degToRad(90.0)), ring, 0, 1.5);
  EXPECT_NEAR(arc.centre.x, 1.0, 1e-12);
  EXPECT_NEAR(arc.centre.y, 2.2, 1e-12);
  EXPECT_NEAR(std::abs(arc.axis), kPi, 1e-12);
  EXPECT_NEAR(arc.halfAperture, degToRad(11.25), 1e-12);
  const Point2 tip = arc.axisPoint();
  EXPECT_NEAR(tip.x, -0.5, 1e-12);
  EXPECT_NEAR(tip.y, 2.2, 1e-12);
  // Angular extent: +-11.25 degrees around 180, across the +-pi seam.
  EXPECT_TRUE(arc.containsBearing(degToRad(-170.0)));
  EXPECT_TRUE(arc.containsBearing(degToRad(169.0)));
  EXPECT_FALSE(arc.containsBearing(degToRad(-168.0)));
}
