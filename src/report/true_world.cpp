#include "scenario_world.h"

#include <sonarslam/io/rawlog_reader.h>
#include <sonarslam/report/true_world.h>

namespace sonarslam::report
{
std::optional<TrueWorld> trueWorldFromRawlog(const std::string& rawlogPath)
{
  const io::Run run = io::readRun(rawlogPath);
  if (!run.summary.scenarioText) return std::nullopt;
  return trueWorldFromScenarioText(*run.summary.scenarioText, rawlogPath);
}

}  // namespace sonarslam::report
