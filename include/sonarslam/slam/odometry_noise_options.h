#pragma once
/// The `[odometry_noise]` INI section: the OdometryNoiseModel as loadable options.

#include <sonarslam/slam/odometry_noise.h>

#include <mrpt/config/CLoadableOptions.h>

namespace sonarslam::slam
{
/// Reads and writes the keys of OdometryNoiseModel: its growth and six sigmas, each in [0, 10];
/// unknown keys are an error.
struct OdometryNoiseOptions : public mrpt::config::CLoadableOptions
{
  OdometryNoiseModel model;

  void loadFromConfigFile(const mrpt::config::CConfigFileBase& source,
                          const std::string& section) override;
  void saveToConfigFile(mrpt::config::CConfigFileBase& target,
                        const std::string& section) const override;
};

}  // namespace sonarslam::slam
