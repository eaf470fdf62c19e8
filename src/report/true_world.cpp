#include "scenario_world.h"

#include <sonarslam/io/rawlog_reader.h>
#include <sonarslam/report/true_world.h>

namespace sonarslam::report
{
std::optional<TrueWorld> trueWorldFromRawlog(const std::string& rawlogPath)
{
  // Only the scenario text is needed, and it comes first: a log truncated further on still
  // describes its world.
  io::RawlogReadOptions reading;
  reading.allowTruncated = true;
  const io::Run run = io::readRun(rawlogPath, reading);
  if (!run.summary.scenarioText) return std::nullopt;
  return trueWorldFromScenarioText(*run.summary.scenarioText, rawlogPath);
}

}  // namespace sonarslam::report
