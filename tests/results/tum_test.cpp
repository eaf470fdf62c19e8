#include "temporary_path.h"

#include <gtest/gtest.h>
#include <sonarslam/core/angle.h>
#include <sonarslam/results/tum.h>

#include <fstream>

using namespace sonarslam;

TEST(TumFile, RoundTripAndQuaternionOfAYaw)
{
  const std::vector<results::StampedPose> trajectory = {{1.5, Pose2(1, 2, degToRad(90))},
                                                   {1.6, Pose2(-3, 0.5, degToRad(-170))}};
  const auto path = test_support::temporaryPath("traj.tum");
  results::writeTum(path, trajectory);
  std::ifstream in(path);
  double t, x, y, z, qx, qy, qz, qw;
  in >> t >> x >> y >> z >> qx >> qy >> qz >> qw;
  // A 90 degree yaw is the quaternion (0, 0, sin 45, cos 45).
  EXPECT_NEAR(qz, std::sqrt(0.5), 1e-9);
  EXPECT_NEAR(qw, std::sqrt(0.5), 1e-9);
  EXPECT_DOUBLE_EQ(z, 0.0);
  const auto back = results::readTum(path);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_NEAR(back[1].pose.x, -3, 1e-9);
  EXPECT_NEAR(angleDifference(back[1].pose.phi, degToRad(-170)), 0, 1e-9);
}

TEST(TumFile, MalformedLineIsNamed)
{
  const auto path = test_support::temporaryPath("bad.tum");
  std::ofstream(path) << "1 2 3 0 0 0 0 1\n1.1 2 3\n";
  try
  {
    results::readTum(path);
    FAIL();
  }
  catch (const std::runtime_error& e)
  {
    EXPECT_NE(std::string(e.what()).find(path + ":2"), std::string::npos) << e.what();
  }
}
