#include <sonarslam/core/option_reader.h>
#include <sonarslam/detect/line_detector.h>
#include <sonarslam/detect/line_fit.h>

#include <mrpt/config/CConfigFileBase.h>

#include <cmath>

namespace sonarslam::detect
{
void LineDetectorOptions::loadFromConfigFile(const mrpt::config::CConfigFileBase& config,
                                             const std::string& section)
{
  OptionReader in(config, section);
  enabled = in.flag("enabled", enabled);
  fit = in.choice("fit", fit == LineFitMethod::Tangent ? "tangent" : "centerline",
                  {"centerline", "tangent"}) == "tangent"
            ? LineFitMethod::Tangent
            : LineFitMethod::Centerline;
  beamAperture = degToRad(in.real("beam_aperture_deg", radToDeg(beamAperture), 1.0, 90.0));
  similarity.absolute = in.real("range_tolerance_m", similarity.absolute, 0.0, 10.0);
  similarity.fraction = in.real("range_tolerance_fraction", similarity.fraction, 0.0, 1.0);
  maxNormalDeviation =
      degToRad(in.real("max_normal_deviation_deg", radToDeg(maxNormalDeviation), 0.0, 90.0));
  rangeStd = in.real("range_std_m", rangeStd, 1e-4, 10.0);
  rangeStdFraction = in.real("range_std_fraction", rangeStdFraction, 0.0, 1.0);
  in.rejectUnknownKeys();
}

void LineDetectorOptions::saveToConfigFile(mrpt::config::CConfigFileBase& config,
                                           const std::string& section) const
{
  config.write(section, "enabled", enabled);
  config.write(section, "fit",
               std::string(fit == LineFitMethod::Tangent ? "tangent" : "centerline"));
  config.write(section, "beam_aperture_deg", radToDeg(beamAperture));
  config.write(section, "range_tolerance_m", similarity.absolute);
  config.write(section, "range_tolerance_fraction", similarity.fraction);
  config.write(section, "max_normal_deviation_deg", radToDeg(maxNormalDeviation));
  config.write(section, "range_std_m", rangeStd);
  config.write(section, "range_std_fraction", rangeStdFraction);
}

LineDetector::LineDetector(const LineDetectorOptions& options) : options_(options) {}

std::optional<LineFeature> LineDetector::lineFromTriplet(const SonarRing& ring,
                                                         const SimilarTriplet& triplet) const
{
  const std::size_t sensors[3] = {triplet.sensors.clockwise, triplet.sensors.middle,
                                  triplet.sensors.counterClockwise};
  const double ranges[3] = {triplet.clockwiseRange, triplet.middleRange,
                            triplet.counterClockwiseRange};
  std::vector<Point2> centres, axisPoints;
  std::vector<double> radii, sigmas;
  for (int k = 0; k < 3; ++k)
  {
    const Pose2& mount = ring.sensor(sensors[k]).onRobot;
    centres.push_back({mount.x, mount.y});
    axisPoints.push_back(
        {mount.x + ranges[k] * std::cos(mount.phi), mount.y + ranges[k] * std::sin(mount.phi)});
    radii.push_back(ranges[k]);
    sigmas.push_back(options_.rangeStd + options_.rangeStdFraction * ranges[k]);
  }
  const Pose2& middle = ring.sensor(triplet.sensors.middle).onRobot;
  const auto fitted = options_.fit == LineFitMethod::Tangent
                          ? fitLineTangentToCircles(centres, radii, sigmas, middle.phi)
                          : fitLineThroughPoints(axisPoints, sigmas);
  if (!fitted) return std::nullopt;
  if (std::abs(angleDifference(fitted->alpha, middle.phi)) > options_.maxNormalDeviation)
    return std::nullopt;
  const Point2 middleCentre{middle.x, middle.y};
  const double halfAperture = 0.5 * options_.beamAperture;
  const auto endA = rayMeetsLine(middleCentre, middle.phi - halfAperture, fitted->rho,
                                 fitted->alpha);
  const auto endB = rayMeetsLine(middleCentre, middle.phi + halfAperture, fitted->rho,
                                 fitted->alpha);
  if (!endA || !endB) return std::nullopt;
  LineFeature line;
  line.rho = fitted->rho;
  line.alpha = fitted->alpha;
  line.covariance = fitted->covariance;
  line.endpointA = *endA;
  line.endpointB = *endB;
  line.clockwiseSensor = triplet.sensors.clockwise;
  line.middleSensor = triplet.sensors.middle;
  line.counterClockwiseSensor = triplet.sensors.counterClockwise;
  return line;
}

std::vector<LineFeature> LineDetector::detect(const SonarScan& scan) const
{
  std::vector<LineFeature> lines;
  if (!options_.enabled) return lines;
  for (const SimilarTriplet& triplet : similarTriplets(scan, options_.similarity))
  {
    if (!triplet.middleIsShortest()) continue;
    if (auto line = lineFromTriplet(*scan.ring, triplet)) lines.push_back(*line);
  }
  return lines;
}

}  // namespace sonarslam::detect
