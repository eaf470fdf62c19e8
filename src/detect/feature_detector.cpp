#include <sonarslam/detect/feature_detector.h>
#include <sonarslam/core/range_noise.h>

#include <mrpt/config/CConfigFileBase.h>

namespace sonarslam::detect
{
DetectorOptions DetectorOptions::fromConfig(const mrpt::config::CConfigFileBase& config)
{
  DetectorOptions options;
  options.ringTiming.loadFromConfigFile(config, "ring_timing");
  options.input.loadFromConfigFile(config, "input");
  options.tbf.loadFromConfigFile(config, "tbf");
  options.wallRejection.loadFromConfigFile(config, "wall_rejection");
  options.line.loadFromConfigFile(config, "line_detector");
  options.motionLines.loadFromConfigFile(config, "motion_lines");
  return options;
}

void DetectorOptions::saveTo(mrpt::config::CConfigFileBase& config) const
{
  ringTiming.saveToConfigFile(config, "ring_timing");
  input.saveToConfigFile(config, "input");
  tbf.saveToConfigFile(config, "tbf");
  wallRejection.saveToConfigFile(config, "wall_rejection");
  line.saveToConfigFile(config, "line_detector");
  motionLines.saveToConfigFile(config, "motion_lines");
}

double freshEchoShare(const StepReadings& readings)
{
  std::size_t echoing = 0, fresh = 0;
  for (std::size_t i = 0; i < readings.latest.size(); ++i)
  {
    if (!readings.latest[i]) continue;
    ++echoing;
    fresh += i < readings.fresh.size() && readings.fresh[i];
  }
  return echoing > 0 ? double(fresh) / double(echoing) : 1.0;
}

FeatureDetector::FeatureDetector(const DetectorOptions& options)
    : timeline_(options.ringTiming, options.input), points_(options.tbf, options.wallRejection), lines_(options.line),
      motionLines_(options.motionLines, options.line.wallLobe),
      rangeStd_(options.line.rangeStd),
      rangeStdFraction_(options.line.rangeStdFraction),
      wallLobe_(options.line.wallLobe)
{
}

StepFeatures FeatureDetector::process(const Step& step)
{
  StepFeatures features;
  features.step = step.index;
  features.time = step.time;
  features.odometry = step.odometry;
  const StepReadings readings = timeline_.next(step);
  features.freshReadings = readings.fresh.size() - readings.repeated;
  features.repeatedReadings = readings.repeated;
  features.freshEchoShare = freshEchoShare(readings);
  const SonarRing& ring = *step.scan.ring;
  for (const SonarReading& r : readings.echoes)
  {
    RangeReading out;
    out.sensor = r.sensor;
    out.range = r.range;
    out.rangeStd = rangeSigma(rangeStd_, rangeStdFraction_, r.range);
    out.transducer = between(step.odometry, r.transducer);
    out.aperture = ring.aperture();
    out.wallLobe = wallLobe_;
    out.minRange = ring.minRange();
    out.maxRange = ring.maxRange();
    features.readings.push_back(out);
  }
  features.lines = lines_.detect(step.odometry, step.scan, readings);
  // Motion lines from the sonars of no usable triplet (where the triplet detector cannot see
  // a wall), and never from readings that already made a triplet line.
  std::vector<bool> skip(ring.size(), false);
  if (!motionLines_.options().allSensors)
    for (const SonarRing::Triplet& triplet : ring.adjacentTriplets())
      if (lines_.normalTolerance(ring, triplet))
        skip[triplet.clockwise] = skip[triplet.middle] = skip[triplet.counterClockwise] = true;
  if (motionLines_.options().skipTripletReadings)
    for (const LineFeature& line : features.lines)
      skip[line.clockwiseSensor] = skip[line.middleSensor] =
          skip[line.counterClockwiseSensor] = true;
  motionLines_.setAperture(ring.aperture());
  for (LineFeature& line : motionLines_.process(step.odometry, readings, skip))
    features.lines.push_back(line);
  // Wall readings the footprint test found stay out of TBF, like those of similar triplets.
  const bool footprint = points_.wallRejection().enabled && points_.wallRejection().motionFootprint;
  features.points = points_.process(step.odometry, step.scan, readings,
                                    footprint ? motionLines_.wallReadings()
                                              : std::vector<SonarReading>{});
  features.windowSlots = points_.window().capacity();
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
