#include <mrpt/config/CConfigFileBase.h>
#include <sonarslam/core/option_reader.h>
#include <sonarslam/slam/odometry_noise_options.h>

namespace sonarslam::slam
{
void OdometryNoiseOptions::loadFromConfigFile(const mrpt::config::CConfigFileBase& source,
                                              const std::string& section)
{
  OptionReader in(source, section);
  model.growth = in.choice("growth", model.growth, kOdometryNoiseGrowthNames);
  model.sigmaXyPerM = in.real("sigma_xy_per_m", model.sigmaXyPerM, 0.0, 10.0);
  model.sigmaXyPerRad = in.real("sigma_xy_per_rad", model.sigmaXyPerRad, 0.0, 10.0);
  model.sigmaThetaPerRad = in.real("sigma_theta_per_rad", model.sigmaThetaPerRad, 0.0, 10.0);
  model.sigmaThetaPerM = in.real("sigma_theta_per_m", model.sigmaThetaPerM, 0.0, 10.0);
  model.sigmaXyMin = in.real("sigma_xy_min", model.sigmaXyMin, 0.0, 10.0);
  model.sigmaThetaMin = in.real("sigma_theta_min", model.sigmaThetaMin, 0.0, 10.0);
  in.rejectUnknownKeys();
  // The sigmas' defaults are a linear model's: read as a walk's they would mean other noise
  // (sigma_xy_per_m 0.003 per increment of 1.5 cm is 4.5e-5 m; per metre of a walk, 3.7e-4 m
  // over the same 1.5 cm), so a walk states all of its own.
  if (model.growth == OdometryNoiseGrowth::RandomWalk)
  {
    std::string missing;
    for (const char* key : kOdometrySigmaKeys)
      if (!in.present(key)) missing += std::string(missing.empty() ? "" : ", ") + key;
    if (!missing.empty())
      throw ConfigError(in.where("growth") + " = random_walk needs its own sigmas (the defaults are "
                        "a linear model's); missing: " + missing +
                        ". `sonarslam calibrate --growth random_walk` fits and writes them");
  }
  if (model.sigmaXyMin <= 0.0 || model.sigmaThetaMin <= 0.0)
    throw ConfigError(in.where("sigma_xy_min / sigma_theta_min") +
                      ": the floors must be positive, or a standing robot would get a "
                      "singular prediction covariance");
}

void OdometryNoiseOptions::saveToConfigFile(mrpt::config::CConfigFileBase& target,
                                            const std::string& section) const
{
  target.write(section, "growth", toString(model.growth, kOdometryNoiseGrowthNames));
  target.write(section, "sigma_xy_per_m", model.sigmaXyPerM);
  target.write(section, "sigma_xy_per_rad", model.sigmaXyPerRad);
  target.write(section, "sigma_theta_per_rad", model.sigmaThetaPerRad);
  target.write(section, "sigma_theta_per_m", model.sigmaThetaPerM);
  target.write(section, "sigma_xy_min", model.sigmaXyMin);
  target.write(section, "sigma_theta_min", model.sigmaThetaMin);
}

}  // namespace sonarslam::slam
