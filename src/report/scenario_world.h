#pragma once
/// Rebuilding the true world from a simulator scenario's text. Implemented by
/// scenario_world.cpp over the sim stage, or by scenario_world_unavailable.cpp in a build
/// without it (see CMakeLists.txt).

#include <sonarslam/report/true_world.h>

// trueWorldFromScenarioText is declared in include/sonarslam/report/true_world.h.
