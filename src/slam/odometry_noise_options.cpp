#include <mrpt/config/CConfigFileBase.h>
#include <sonarslam/core/option_reader.h>
#include <sonarslam/slam/odometry_noise_options.h>

namespace sonarslam::slam
{
void OdometryNoiseOptions::loadFromConfigFile(const mrpt::config::CConfigFileBase& source,
                                              const std::string& section)
{
  OptionReader in(source, section);
  const OdometryNoiseGrowth before = model.growth;
  model.growth = in.choice("growth", model.growth, kOdometryNoiseGrowthNames);
  model.sigmaXyPerM = in.real("sigma_xy_per_m", model.sigmaXyPerM, 0.0, 10.0);
  model.sigmaXyPerRad = in.real("sigma_xy_per_rad", model.sigmaXyPerRad, 0.0, 10.0);
  model.sigmaThetaPerRad = in.real("sigma_theta_per_rad", model.sigmaThetaPerRad, 0.0, 10.0);
  model.sigmaThetaPerM = in.real("sigma_theta_per_m", model.sigmaThetaPerM, 0.0, 10.0);
  model.sigmaXyMin = in.real("sigma_xy_min", model.sigmaXyMin, 0.0, 10.0);
  model.sigmaThetaMin = in.real("sigma_theta_min", model.sigmaThetaMin, 0.0, 10.0);
  in.rejectUnknownKeys();
  std::string given, missing;  // the sigmas' keys the section has, and those it lacks
  for (const char* key : kOdometrySigmaKeys)
  {
    std::string& list = in.present(key) ? given : missing;
    list += (list.empty() ? "" : ", ") + std::string(key);
  }
  // The same number means other noise under the two forms (0.003 per metre of a linear model is
  // 6e-5 m over a 2 cm increment, of a walk 4.2e-4 m), and a file written before the default
  // became the walk meant linear: sigmas without their growth are refused, not guessed.
  if (!given.empty() && !in.present("growth"))
    throw ConfigError(in.where(given.substr(0, given.find(','))) + ": sigmas (" + given +
                      ") without growth, which says what they mean: growth = random_walk (the "
                      "default: the sigmas of one metre driven and one radian turned) or growth = "
                      "linear (the sigmas of one increment, what files written before the walk became "
                      "the default meant)");
  // Missing sigmas take the values of the form read over, which under another form would mean
  // other noise: that form states all of its own.
  if (model.growth != before && !missing.empty())
    throw ConfigError(in.where("growth") + " = " + toString(model.growth, kOdometryNoiseGrowthNames) +
                      " needs its own sigmas (the defaults are a " +
                      toString(before, kOdometryNoiseGrowthNames) + " model's); missing: " + missing +
                      ". `sonarslam calibrate --growth " + toString(model.growth, kOdometryNoiseGrowthNames) +
                      "` fits and writes them");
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
