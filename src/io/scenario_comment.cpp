#include <mrpt/obs/CObservationComment.h>
#include "io/scenario_comment.h"

namespace sonarslam::io
{
namespace
{
// CObservationComment serialises its text and timestamp only (not the sensor label), so the
// text itself carries the marker line.
const std::string kMarkerLine = "# sonarslam scenario\n";
}  // namespace

std::optional<std::string> scenarioTextOf(const mrpt::obs::CObservationComment& comment)
{
  if (comment.text.compare(0, kMarkerLine.size(), kMarkerLine) != 0) return std::nullopt;
  return comment.text.substr(kMarkerLine.size());
}

void makeScenarioComment(const std::string& scenarioText, double time,
                         mrpt::obs::CObservationComment& comment)
{
  comment.sensorLabel = kScenarioCommentLabel;
  comment.text = kMarkerLine + scenarioText;
  comment.timestamp = mrpt::Clock::fromDouble(time);
}

}  // namespace sonarslam::io
