#pragma once
/// Rebuilding the true world from a simulator scenario's text. Implemented by
/// scenario_world.cpp over the sim stage, or by scenario_world_unavailable.cpp in a build
/// without it (see CMakeLists.txt).

#include <sonarslam/report/true_world.h>

#include <string>

namespace sonarslam::report
{
/// The walls and point reflectors of the scenario `text` (named `sourceName` in messages).
/// Throws when the text does not parse, or when this build has no simulator stage.
TrueWorld trueWorldFromScenarioText(const std::string& text, const std::string& sourceName);

}  // namespace sonarslam::report
