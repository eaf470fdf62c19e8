#include <sonarslam/core/option_reader.h>
#include <sonarslam/core/range_noise.h>
#include <sonarslam/detect/line_detector.h>
#include "detect/line_fit.h"

#include <mrpt/config/CConfigFileBase.h>

#include <algorithm>
#include <cmath>

namespace sonarslam::detect
{
namespace
{
/// Whether the fit's readings are compatible with the perpendicular-echo model.
bool residualsAcceptable(const FittedLine& fitted, const LineDetectorOptions& options,
                         const ChiSquareQuantiles& quantiles)
{
  if (options.fit == LineFitMethod::Centerline || options.residualChi2Probability >= 1.0 ||
      fitted.residualDof < 1)
    return true;
  return fitted.residualChiSquare <= quantiles(fitted.residualDof);
}
}  // namespace

void LineDetectorOptions::loadFromConfigFile(const mrpt::config::CConfigFileBase& config,
                                             const std::string& section)
{
  OptionReader in(config, section);
  enabled = in.flag("enabled", enabled);
  fit = in.choice("fit", fit, kLineFitMethodNames);
  extent = in.choice("extent", extent, kLineExtentNames);
  extentMargin = in.real("extent_margin_m", extentMargin, 0.0, 10.0);
  beamAperture = in.degreesOrAuto("beam_aperture_deg", beamAperture, 1.0, 90.0);
  similarity.absolute = in.real("range_tolerance_m", similarity.absolute, 0.0, 10.0);
  similarity.fraction = in.real("range_tolerance_fraction", similarity.fraction, 0.0, 1.0);
  wallLobe = degToRad(in.real("wall_lobe_deg", radToDeg(wallLobe), 1.0, 90.0));
  maxNormalDeviation =
      in.degreesOrAuto("max_normal_deviation_deg", maxNormalDeviation, 0.0, 90.0);
  rangeStd = in.real("range_std_m", rangeStd, 1e-4, 10.0);
  rangeStdFraction = in.real("range_std_fraction", rangeStdFraction, 0.0, 1.0);
  residualChi2Probability =
      in.real("residual_chi2_probability", residualChi2Probability, 0.5, 1.0);
  rejectUnresolvedNormal = in.flag("reject_unresolved_normal", rejectUnresolvedNormal);
  in.rejectUnknownKeys();
}

void LineDetectorOptions::saveToConfigFile(mrpt::config::CConfigFileBase& config,
                                           const std::string& section) const
{
  config.write(section, "enabled", enabled);
  config.write(section, "fit", toString(fit, kLineFitMethodNames));
  config.write(section, "extent", toString(extent, kLineExtentNames));
  config.write(section, "extent_margin_m", extentMargin);
  config.write(section, "beam_aperture_deg", degreesOrAutoText(beamAperture));
  config.write(section, "range_tolerance_m", similarity.absolute);
  config.write(section, "range_tolerance_fraction", similarity.fraction);
  config.write(section, "wall_lobe_deg", radToDeg(wallLobe));
  config.write(section, "max_normal_deviation_deg", degreesOrAutoText(maxNormalDeviation));
  config.write(section, "range_std_m", rangeStd);
  config.write(section, "range_std_fraction", rangeStdFraction);
  config.write(section, "residual_chi2_probability", residualChi2Probability);
  config.write(section, "reject_unresolved_normal", rejectUnresolvedNormal);
}

LineDetector::LineDetector(const LineDetectorOptions& options)
    : options_(options), residualQuantiles_(options.residualChi2Probability)
{
}

std::optional<double> LineDetector::normalTolerance(const SonarRing& ring,
                                                    const SonarRing::Triplet& triplet) const
{
  const double middle = ring.sensor(triplet.middle).onRobot.phi;
  const double gap =
      std::max(std::abs(angleDifference(ring.sensor(triplet.clockwise).onRobot.phi, middle)),
               std::abs(angleDifference(ring.sensor(triplet.counterClockwise).onRobot.phi, middle)));
  if (gap >= options_.wallLobe) return std::nullopt;  // no wall all three beams hear
  return options_.maxNormalDeviation.value_or(options_.wallLobe - gap);
}

std::optional<LineFeature> LineDetector::lineFromTriplet(const SonarRing& ring,
                                                         const SimilarTriplet& triplet) const
{
  const Pose2 mounts[3] = {ring.sensor(triplet.sensors.clockwise).onRobot,
                           ring.sensor(triplet.sensors.middle).onRobot,
                           ring.sensor(triplet.sensors.counterClockwise).onRobot};
  return fitTriplet(ring, triplet, mounts);
}

std::optional<LineFeature> LineDetector::fitTriplet(const SonarRing& ring,
                                                    const SimilarTriplet& triplet,
                                                    const Pose2 transducers[3]) const
{
  const auto tolerance = normalTolerance(ring, triplet.sensors);
  if (!tolerance) return std::nullopt;
  const double ranges[3] = {triplet.clockwiseRange, triplet.middleRange,
                            triplet.counterClockwiseRange};
  std::vector<Point2> centres, axisPoints;
  std::vector<double> radii, sigmas;
  for (int k = 0; k < 3; ++k)
  {
    const Pose2& mount = transducers[k];
    centres.push_back({mount.x, mount.y});
    axisPoints.push_back(
        {mount.x + ranges[k] * std::cos(mount.phi), mount.y + ranges[k] * std::sin(mount.phi)});
    radii.push_back(ranges[k]);
    sigmas.push_back(rangeSigma(options_.rangeStd, options_.rangeStdFraction, ranges[k]));
  }
  const Pose2& middle = transducers[1];
  std::optional<FittedLine> fitted;
  switch (options_.fit)
  {
    case LineFitMethod::Centerline: fitted = fitLineThroughPoints(axisPoints, sigmas); break;
    case LineFitMethod::Tangent:
      fitted = fitLineTangentToCircles(centres, radii, sigmas, middle.phi);
      break;
    case LineFitMethod::Hybrid: fitted = fitLineHybrid(axisPoints, centres, radii, sigmas); break;
  }
  if (!fitted || !residualsAcceptable(*fitted, options_, residualQuantiles_)) return std::nullopt;
  if (std::abs(angleDifference(fitted->alpha, middle.phi)) > *tolerance) return std::nullopt;
  // A direction known less well than the tolerance passes the test above by noise alone, and
  // so does the bearing of a compact reflector that all three beams hear (LineDetectorOptions::
  // rejectUnresolvedNormal).
  if (options_.rejectUnresolvedNormal && !(std::sqrt(fitted->covariance(1, 1)) <= *tolerance))
    return std::nullopt;
  Point2 endA, endB;
  if (options_.extent == LineExtent::Feet)
  {
    // The foot of each transducer's perpendicular on the line: where the perpendicular-echo
    // model places the reflection it heard. Ordered along the line direction (-sin, cos).
    const double c = std::cos(fitted->alpha), s = std::sin(fitted->alpha);
    double low = 0, high = 0;
    for (int k = 0; k < 3; ++k)
    {
      const double along = -transducers[k].x * s + transducers[k].y * c;
      low = k == 0 ? along : std::min(low, along);
      high = k == 0 ? along : std::max(high, along);
    }
    low -= options_.extentMargin;
    high += options_.extentMargin;
    endA = {fitted->rho * c - low * s, fitted->rho * s + low * c};
    endB = {fitted->rho * c - high * s, fitted->rho * s + high * c};
  }
  else
  {
    const Point2 middleCentre{middle.x, middle.y};
    const double halfAperture = 0.5 * options_.beamAperture.value_or(ring.aperture());
    const auto edgeA =
        rayMeetsLine(middleCentre, middle.phi - halfAperture, fitted->rho, fitted->alpha);
    const auto edgeB =
        rayMeetsLine(middleCentre, middle.phi + halfAperture, fitted->rho, fitted->alpha);
    if (!edgeA || !edgeB) return std::nullopt;
    endA = *edgeA;
    endB = *edgeB;
  }
  LineFeature line;
  line.rho = fitted->rho;
  line.alpha = fitted->alpha;
  line.covariance = fitted->covariance;
  line.endpointA = endA;
  line.endpointB = endB;
  line.clockwiseSensor = triplet.sensors.clockwise;
  line.middleSensor = triplet.sensors.middle;
  line.counterClockwiseSensor = triplet.sensors.counterClockwise;
  return line;
}

std::vector<LineFeature> LineDetector::detect(const SonarScan& scan) const
{
  checkScan(scan, "LineDetector");
  std::vector<LineFeature> lines;
  if (!options_.enabled) return lines;
  for (const SimilarTriplet& triplet : similarTriplets(scan, options_.similarity))
  {
    if (!triplet.middleIsShortest()) continue;
    if (!scan.listed.empty() && !scan.listed.at(triplet.sensors.middle)) continue;
    if (auto line = lineFromTriplet(*scan.ring, triplet)) lines.push_back(*line);
  }
  return lines;
}

std::vector<LineFeature> LineDetector::detect(const Pose2& odometry, const SonarScan& scan,
                                              const StepReadings& readings) const
{
  checkScan(scan, "LineDetector");
  std::vector<LineFeature> lines;
  if (!options_.enabled) return lines;
  for (const SimilarTriplet& triplet : similarTriplets(scan, options_.similarity))
  {
    if (!triplet.middleIsShortest() || !readings.fresh.at(triplet.sensors.middle)) continue;
    const std::size_t sensors[3] = {triplet.sensors.clockwise, triplet.sensors.middle,
                                    triplet.sensors.counterClockwise};
    Pose2 transducers[3];
    for (int k = 0; k < 3; ++k)
    {
      const auto& reading = readings.latest.at(sensors[k]);
      transducers[k] = reading ? between(odometry, reading->transducer)
                               : scan.ring->sensor(sensors[k]).onRobot;
    }
    if (auto line = fitTriplet(*scan.ring, triplet, transducers)) lines.push_back(*line);
  }
  return lines;
}

}  // namespace sonarslam::detect
