#pragma once
/// A simulated rawlog carries its scenario (the ground-truth world) as a CObservationComment.

#include <optional>
#include <string>

namespace mrpt::obs
{
class CObservationComment;
}

namespace sonarslam::io
{
/// Sensor label of the comment that holds the scenario text.
inline const char* const kScenarioCommentLabel = "SCENARIO";

/// The scenario text of a comment written by makeScenarioComment, or nothing for any other comment.
std::optional<std::string> scenarioTextOf(const mrpt::obs::CObservationComment& comment);

/// Fills `comment` with `scenarioText`, labelled so that scenarioTextOf finds it again.
void makeScenarioComment(const std::string& scenarioText, double time,
                         mrpt::obs::CObservationComment& comment);

}  // namespace sonarslam::io
