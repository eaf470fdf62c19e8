#pragma once
/// The `[output_pose]` INI section: the OutputPoseSettings as loadable options.

#include <mrpt/config/CLoadableOptions.h>
#include <sonarslam/slam/output_pose.h>

namespace sonarslam::slam
{
/// Reads and writes the keys of OutputPoseSettings (ranges in the loader); unknown keys are an
/// error.
struct OutputPoseOptions : public mrpt::config::CLoadableOptions
{
  OutputPoseSettings settings;

  void loadFromConfigFile(const mrpt::config::CConfigFileBase& source,
                          const std::string& section) override;
  void saveToConfigFile(mrpt::config::CConfigFileBase& target,
                        const std::string& section) const override;
};

}  // namespace sonarslam::slam
