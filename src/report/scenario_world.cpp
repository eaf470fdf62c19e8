#include "scenario_world.h"

#include <sonarslam/sim/scenario.h>

namespace sonarslam::report
{
TrueWorld trueWorldFromScenarioText(const std::string& text, const std::string& sourceName)
{
  const sim::Scenario scenario = sim::Scenario::fromText(text, sourceName);
  TrueWorld world;
  for (const auto& wall : scenario.world().walls()) world.walls.push_back({wall.from, wall.to});
  for (const auto& reflector : scenario.world().pointReflectors())
    world.reflectors.push_back(reflector.position);
  return world;
}

}  // namespace sonarslam::report
