#include <sonarslam/detect/feature_detector.h>

#include <mrpt/config/CConfigFileBase.h>

namespace sonarslam::detect
{
DetectorOptions DetectorOptions::fromConfig(const mrpt::config::CConfigFileBase& config)
{
  DetectorOptions options;
  options.tbf.loadFromConfigFile(config, "tbf");
  options.wallRejection.loadFromConfigFile(config, "wall_rejection");
  options.line.loadFromConfigFile(config, "line_detector");
  return options;
}

void DetectorOptions::saveTo(mrpt::config::CConfigFileBase& config) const
{
  tbf.saveToConfigFile(config, "tbf");
  wallRejection.saveToConfigFile(config, "wall_rejection");
  line.saveToConfigFile(config, "line_detector");
}

FeatureDetector::FeatureDetector(const DetectorOptions& options)
    : points_(options.tbf, options.wallRejection), lines_(options.line)
{
}

StepFeatures FeatureDetector::process(const Step& step)
{
  StepFeatures features;
  features.step = step.index;
  features.time = step.time;
  features.odometry = step.odometry;
  features.points = points_.process(step.odometry, step.scan, step.index);
  features.lines = lines_.detect(step.scan);
  return features;
}

std::vector<StepFeatures> detectRun(const std::vector<Step>& steps,
                                    const DetectorOptions& options)
{
  FeatureDetector detector(options);
  std::vector<StepFeatures> run;
  run.reserve(steps.size());
  for (const Step& step : steps) run.push_back(detector.process(step));
  return run;
}

}  // namespace sonarslam::detect
