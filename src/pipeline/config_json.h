#pragma once
/// The effective configuration of a command, as the `config` entry of its JSON outputs.

#include <nlohmann/json.hpp>

namespace mrpt::config
{
class CConfigFileBase;
}

namespace sonarslam::pipeline
{
/// {section: {key: value}} of every section in `config`; numbers and booleans typed, so that
/// tools reading detection.json or metrics.json compare values, not strings.
nlohmann::json configAsJson(const mrpt::config::CConfigFileBase& config);

}  // namespace sonarslam::pipeline
