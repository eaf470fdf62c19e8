// Scenario files: the committed ones load, and bad input is a clear error naming file and key.
#include <sonarslam/core/angle.h>
#include <sonarslam/sim/scenario.h>
#include "scenario_text.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

namespace sonarslam::sim
{
namespace
{
using test::errorOf;
using test::kMinimal;
using test::replaced;

const std::string kScenarioDir = std::string(SONARSLAM_SOURCE_DIR) + "/datasets/scenarios/";

std::string readFile(const std::string& path)
{
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}



}  // namespace

TEST(SimScenario, MinimalScenarioLoadsWithDefaults)
{
  const auto scenario = Scenario::fromText(kMinimal, "minimal.ini");
  EXPECT_EQ(scenario.name(), "minimal");
  EXPECT_EQ(scenario.defaultSeed(), 5u);
  EXPECT_EQ(scenario.ring()->size(), 8u);
  EXPECT_EQ(scenario.world().walls().size(), 4u);
  EXPECT_EQ(scenario.text(), kMinimal);
  // 2 m at the default 0.15 m/s, no turn: 13.33 s, so steps at 0.0 .. 13.4 s at 10 Hz.
  EXPECT_EQ(scenario.stepCount(), 135u);
}

TEST(SimScenario, TheFormatExampleInTheHeaderIsAValidScenario)
{
  // The example in scenario.h's comment is the format's documentation: it must stay valid.
  std::istringstream header(readFile(std::string(SONARSLAM_SOURCE_DIR) +
                                     "/include/sonarslam/sim/scenario.h"));
  const std::string prefix = "///     ";
  std::string line, example;
  while (std::getline(header, line))
    if (line.compare(0, prefix.size(), prefix) == 0) example += line.substr(prefix.size()) + "\n";
  ASSERT_NE(example.find("[scenario]"), std::string::npos);
  const auto scenario = Scenario::fromText(example, "scenario.h");
  EXPECT_EQ(scenario.name(), "home_like");
  EXPECT_EQ(scenario.world().walls().size(), 4u + 4u);
  EXPECT_EQ(scenario.world().poles().size(), 1u);
}

TEST(SimScenario, CommittedScenariosLoad)
{
  for (const char* name : {"home_like", "poles", "pioneer_corridor", "office"})
  {
    const auto scenario = Scenario::fromFile(kScenarioDir + name + ".ini");
    EXPECT_EQ(scenario.name(), name);
    EXPECT_EQ(scenario.ring()->size(), 16u);
    EXPECT_FALSE(scenario.world().pointReflectors().empty());
  }
  EXPECT_EQ(Scenario::fromFile(kScenarioDir + "poles.ini").stepCount(), 565u);
}

TEST(SimScenario, PioneerRingIsTheNonUniformP3dxRing)
{
  const auto ring = Scenario::fromFile(kScenarioDir + "pioneer_corridor.ini").ring();
  EXPECT_DOUBLE_EQ(ring->maxRange(), 4.335);
  // Sensors 7 and 8 both face -90 deg from opposite ends of the robot, as on the P3-DX.
  const auto& s7 = ring->sensor(*ring->indexOfId(7));
  const auto& s8 = ring->sensor(*ring->indexOfId(8));
  EXPECT_NEAR(s7.onRobot.phi, s8.onRobot.phi, 1e-12);
  EXPECT_NEAR(s7.onRobot.x, 0.069, 1e-12);
  EXPECT_NEAR(s8.onRobot.x, -0.157, 1e-12);
}

TEST(SimScenario, PioneerCorridorDoorwayIsSilentAndDoorFramesEcho)
{
  const auto scenario = Scenario::fromFile(kScenarioDir + "pioneer_corridor.ini");
  const auto& physics = scenario.physics();
  // Looking up through the open doorway (x from 2 to 3 in the upper wall): nothing behind it.
  EXPECT_FALSE(physics.firstEcho(scenario.world(), {2.5, 1.0, degToRad(90)}));
  // Looking up at the wall beside it: the wall, 1 m away.
  const auto wall = physics.firstEcho(scenario.world(), {1.0, 1.0, degToRad(90)});
  ASSERT_TRUE(wall);
  EXPECT_NEAR(wall->range, 1.0, 1e-12);
  // Looking down at the first recessed door (x from 3 to 3.9, 0.15 m deep) from 1 m: its
  // back face at 1.15 m.
  const auto door = physics.firstEcho(scenario.world(), {3.45, 1.0, degToRad(-90)});
  ASSERT_TRUE(door);
  EXPECT_NEAR(door->range, 1.15, 1e-12);
  // The door frame's edges are convex edges, the recess's inner corners concave ones.
  std::size_t edges = 0, corners = 0;
  for (const auto& r : scenario.world().pointReflectors())
  {
    edges += r.kind == ReflectorKind::ConvexEdge;
    corners += r.kind == ReflectorKind::ConcaveCorner;
  }
  // 4 recessed doors x (2 edges + 2 corners), the doorway's 2 free ends, 4 corridor corners.
  EXPECT_EQ(edges, 4u * 2u + 2u);
  EXPECT_EQ(corners, 4u * 2u + 4u);
}

TEST(SimScenarioErrors, TypoInAKeyNamesFileSectionAndKey)
{
  const std::string message =
      errorOf(kMinimal + "[physics]\nwall_max_rnge = 50\n");
  EXPECT_NE(message.find("broken.ini"), std::string::npos) << message;
  EXPECT_NE(message.find("[physics]"), std::string::npos) << message;
  EXPECT_NE(message.find("wall_max_rnge"), std::string::npos) << message;
}

TEST(SimScenarioErrors, TypoInAnObjectKeyOrSectionIsAnError)
{
  const std::string inObject = errorOf(replaced(kMinimal, "closed = true", "closd = true"));
  EXPECT_NE(inObject.find("[wall room]"), std::string::npos) << inObject;
  EXPECT_NE(inObject.find("closd"), std::string::npos) << inObject;
  const std::string section = errorOf(kMinimal + "[phyiscs]\nbeam_sigma_deg = 10\n");
  EXPECT_NE(section.find("phyiscs"), std::string::npos) << section;
  EXPECT_NE(errorOf(replaced(kMinimal, "[path]", "[pth]")).find("unknown section [pth]"),
            std::string::npos);
}

TEST(SimScenarioErrors, MissingFileIsAnErrorNamingIt)
{
  try
  {
    Scenario::fromFile(kScenarioDir + "no_such_scenario.ini");
    FAIL() << "a missing file must throw";
  }
  catch (const ScenarioError& e)
  {
    EXPECT_NE(std::string(e.what()).find("no_such_scenario.ini"), std::string::npos);
  }
}

TEST(SimScenarioErrors, OutOfRangeAndMalformedValuesAreErrors)
{
  const std::string probability = errorOf(kMinimal + "[physics]\ndropout_probability = 1.5\n");
  EXPECT_NE(probability.find("dropout_probability"), std::string::npos) << probability;
  EXPECT_NE(probability.find("outside"), std::string::npos) << probability;

  const std::string waypoint = errorOf(replaced(kMinimal, "waypoints = 3 1", "waypoints = 3 1, 2"));
  EXPECT_NE(waypoint.find("waypoints"), std::string::npos) << waypoint;
  EXPECT_NE(waypoint.find("entry 2"), std::string::npos) << waypoint;

  const std::string notANumber = errorOf(replaced(kMinimal, "start = 1 1 0", "start = 1 one 0"));
  EXPECT_NE(notANumber.find("'one' is not a number"), std::string::npos) << notANumber;

  const std::string missing = errorOf(replaced(kMinimal, "waypoints = 3 1", ""));
  EXPECT_NE(missing.find("waypoints: missing"), std::string::npos) << missing;

  const std::string zeroLeg = errorOf(replaced(kMinimal, "waypoints = 3 1", "waypoints = 1 1"));
  EXPECT_NE(zeroLeg.find("zero length"), std::string::npos) << zeroLeg;

  const std::string badPole = errorOf(kMinimal + "[pole leg]\ncentre = 1 1\nradius = -1\n");
  EXPECT_NE(badPole.find("[pole leg] radius"), std::string::npos) << badPole;

  const std::string badRing = errorOf(replaced(kMinimal, "count = 8", "count = 8\nmax_range = 0.1"));
  EXPECT_NE(badRing.find("max_range"), std::string::npos) << badRing;

  const std::string blocked = errorOf(kMinimal + "[pole post]\ncentre = 2 1\nradius = 0.05\n");
  EXPECT_NE(blocked.find("runs through"), std::string::npos) << blocked;

  const std::string choice = errorOf(kMinimal + "[physics]\nno_echo = nothing\n");
  EXPECT_NE(choice.find("no_echo"), std::string::npos) << choice;
}

TEST(SimScenarioErrors, CommittedScenarioWithATypoFails)
{
  // The real files go through the same checks: break one key of home_like.
  const std::string text = readFile(kScenarioDir + "home_like.ini");
  const std::string message = errorOf(replaced(text, "turn_rate_deg = ", "turn_rate_dg = "));
  EXPECT_NE(message.find("turn_rate_dg"), std::string::npos) << message;
}

}  // namespace sonarslam::sim
