#pragma once
// Helpers of the scenario-file tests: break a valid scenario text and read the error it gives.

#include <sonarslam/sim/scenario.h>

#include <stdexcept>
#include <string>

namespace sonarslam::sim::test
{
/// A small valid scenario; tests append or replace lines to break it.
inline const std::string kMinimal = R"([scenario]
seed = 5
[ring]
count = 8
[path]
start = 1 1 0
waypoints = 3 1
[wall room]
points = 0 0, 4 0, 4 3, 0 3
closed = true
)";
/// The message of the ScenarioError that parsing `text` throws, or "" when it does not throw.
inline std::string errorOf(const std::string& text)
{
  try
  {
    Scenario::fromText(text, "broken.ini");
  }
  catch (const ScenarioError& e)
  {
    return e.what();
  }
  return "";
}

/// `text` with its first `what` replaced by `with`; std::logic_error when `what` is missing
/// (the test's own text changed, not the code under test).
inline std::string replaced(std::string text, const std::string& what, const std::string& with)
{
  const auto at = text.find(what);
  if (at == std::string::npos) throw std::logic_error("test text lacks '" + what + "'");
  return text.replace(at, what.size(), with);
}
}  // namespace sonarslam::sim::test
