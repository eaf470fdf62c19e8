// Built instead of scenario_world.cpp when the simulator stage is not part of the build.

#include "scenario_world.h"

#include <stdexcept>

namespace sonarslam::report
{
TrueWorld trueWorldFromScenarioText(const std::string&, const std::string& sourceName)
{
  throw std::runtime_error(sourceName +
                           ": the log embeds a simulator scenario, but this build has no "
                           "simulator stage (sonarslam::sim) to rebuild its world from");
}

}  // namespace sonarslam::report
