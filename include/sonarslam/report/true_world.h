#pragma once
/// The true world of a simulated run, as the report overlays it: walls and point reflectors.

#include <sonarslam/core/pose.h>

#include <optional>
#include <string>
#include <vector>

namespace sonarslam::report
{
/// What the figures and the 3D scene need of a world: its reflecting faces as segments and its
/// point reflectors (corners, edges, poles) as positions. Kept this small so that any source
/// (the simulator's scenario, a hand-made list in a test) can provide it.
struct TrueWorld
{
  struct Segment
  {
    Point2 from, to;
  };
  std::vector<Segment> walls;
  std::vector<Point2> reflectors;
};

/// The true world of a rawlog written by `sonarslam simulate`: rebuilt from the scenario text
/// the simulator embedded in it. Nothing when the log carries no scenario (a real log). Throws
/// when the rawlog cannot be read, when its scenario does not parse, or when this build has no
/// simulator stage to parse it with; the message says which.
std::optional<TrueWorld> trueWorldFromRawlog(const std::string& rawlogPath);

/// The walls and point reflectors of the scenario `text` (named `sourceName` in messages).
/// Throws when the text does not parse, or when this build has no simulator stage.
TrueWorld trueWorldFromScenarioText(const std::string& text, const std::string& sourceName);

}  // namespace sonarslam::report
