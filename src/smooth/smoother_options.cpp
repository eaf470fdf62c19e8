#include <mrpt/config/CConfigFileBase.h>
#include <sonarslam/core/option_reader.h>
#include <sonarslam/smooth/smoother_options.h>

namespace sonarslam::smooth
{
void SmootherOptions::loadFromConfigFile(const mrpt::config::CConfigFileBase& source,
                                         const std::string& section)
{
  OptionReader in(source, section);
  loss = in.choice("loss", loss, kRobustLossNames);
  lossScale = in.real("loss_scale", lossScale, 1e-3, 1e3);
  maxIterations = in.integer("max_iterations", maxIterations, 1, 100000);
  functionTolerance = in.real("function_tolerance", functionTolerance, 0.0, 1.0);
  gradientTolerance = in.real("gradient_tolerance", gradientTolerance, 0.0, 1.0);
  parameterTolerance = in.real("parameter_tolerance", parameterTolerance, 0.0, 1.0);
  linearSolver = in.choice("linear_solver", linearSolver, kLinearSolverNames);
  threads = in.integer("threads", threads, 1, 256);
  landmarkCovariance = in.flag("landmark_covariance", landmarkCovariance);
  radiusPriorStdM = in.real("radius_prior_std_m", radiusPriorStdM, 0.0, 10.0);
  estimateOdometryBias = in.flag("estimate_odometry_bias", estimateOdometryBias);
  causalEverySteps = in.integer("causal_every_steps", causalEverySteps, 0, 100000000);
  if (in.present("cylinder_view_lag_m"))
    throw ConfigError(in.where("cylinder_view_lag_m") +
                      ": the smoother uses the filter's model, set [slam] cylinder_view_lag_m");
  in.rejectUnknownKeys();
}

void SmootherOptions::saveToConfigFile(mrpt::config::CConfigFileBase& target,
                                       const std::string& section) const
{
  target.write(section, "loss", toString(loss, kRobustLossNames));
  target.write(section, "loss_scale", lossScale);
  target.write(section, "max_iterations", maxIterations);
  target.write(section, "function_tolerance", functionTolerance);
  target.write(section, "gradient_tolerance", gradientTolerance);
  target.write(section, "parameter_tolerance", parameterTolerance);
  target.write(section, "linear_solver", toString(linearSolver, kLinearSolverNames));
  target.write(section, "threads", threads);
  target.write(section, "landmark_covariance", landmarkCovariance);
  target.write(section, "radius_prior_std_m", radiusPriorStdM);
  target.write(section, "estimate_odometry_bias", estimateOdometryBias);
  target.write(section, "causal_every_steps", causalEverySteps);
}

}  // namespace sonarslam::smooth
