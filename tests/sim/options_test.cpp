// The options structs of the simulator write what they read (the effective configuration can
// be dumped next to a result and read back), and reject what they do not know.
#include <sonarslam/core/angle.h>
#include <sonarslam/core/option_reader.h>
#include <sonarslam/sim/odometry_model.h>
#include <sonarslam/sim/physics_options.h>
#include <sonarslam/sim/waypoint_path.h>

#include <mrpt/config/CConfigFileMemory.h>

#include <gtest/gtest.h>

namespace sonarslam::sim
{
TEST(SimOptions, PhysicsOptionsSurviveASaveAndLoad)
{
  PhysicsOptions written;
  written.beamSigmaDeg = 12.5;
  written.wallMaxRange = 80;
  written.ghostProbability = 0.25;
  written.airTemperatureC = 31;
  written.noEcho = NoEchoConvention::MaxRange;
  mrpt::config::CConfigFileMemory config;
  written.saveToConfigFile(config, "physics");
  PhysicsOptions read;
  read.loadFromConfigFile(config, "physics");
  EXPECT_DOUBLE_EQ(read.beamSigmaDeg, 12.5);
  EXPECT_DOUBLE_EQ(read.wallMaxRange, 80);
  EXPECT_DOUBLE_EQ(read.ghostProbability, 0.25);
  EXPECT_DOUBLE_EQ(read.airTemperatureC, 31);
  EXPECT_EQ(read.noEcho, NoEchoConvention::MaxRange);
}

TEST(SimOptions, PathAndOdometryOptionsSurviveASaveAndLoad)
{
  PathOptions path;
  path.start = {1, 2, degToRad(30)};
  path.waypoints = {{3, 2}, {3, 4.5}};
  path.laps = 3;
  path.finalHeading = degToRad(-90);
  mrpt::config::CConfigFileMemory config;
  path.saveToConfigFile(config, "path");
  PathOptions pathRead;
  pathRead.loadFromConfigFile(config, "path");
  EXPECT_NEAR(pathRead.start.phi, degToRad(30), 1e-12);
  ASSERT_EQ(pathRead.waypoints.size(), 2u);
  EXPECT_DOUBLE_EQ(pathRead.waypoints[1].y, 4.5);
  EXPECT_EQ(pathRead.laps, 3);
  ASSERT_TRUE(pathRead.finalHeading);
  EXPECT_NEAR(*pathRead.finalHeading, degToRad(-90), 1e-12);

  OdometryOptions odometry;
  odometry.wheelbaseScale = 1.007;
  odometry.wheelNoise = 0.003;
  odometry.saveToConfigFile(config, "odometry");
  OdometryOptions odometryRead;
  odometryRead.loadFromConfigFile(config, "odometry");
  EXPECT_DOUBLE_EQ(odometryRead.wheelbaseScale, 1.007);
  EXPECT_DOUBLE_EQ(odometryRead.wheelNoise, 0.003);
}

TEST(SimOptions, UnknownKeysAreRejected)
{
  mrpt::config::CConfigFileMemory config("[odometry]\nwheel_base = 0.4\n");
  OdometryOptions odometry;
  EXPECT_THROW(odometry.loadFromConfigFile(config, "odometry"), ConfigError);
}

}  // namespace sonarslam::sim
