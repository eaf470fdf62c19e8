#include <mrpt/obs/CObservationComment.h>
#include <sonarslam/io/scenario_comment.h>

namespace sonarslam::io
{
std::optional<std::string> scenarioTextOf(const mrpt::obs::CObservationComment& comment)
{
  if (comment.sensorLabel != kScenarioCommentLabel) return std::nullopt;
  return comment.text;
}

void makeScenarioComment(const std::string& scenarioText, double time,
                         mrpt::obs::CObservationComment& comment)
{
  comment.sensorLabel = kScenarioCommentLabel;
  comment.text = scenarioText;
  comment.timestamp = mrpt::Clock::fromDouble(time);
}

}  // namespace sonarslam::io
