// EkfSlamFilter: cylinder landmarks (point_model = cylinder), their radius fitted to the
// sightings or to the ranges.

#include <sonarslam/core/angle.h>
#include <sonarslam/core/measurement_models.h>
#include "slam/ekf_slam_filter.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace sonarslam::slam
{
void EkfSlamFilter::addCylinderView(std::size_t index, const Vector2& z, double variance)
{
  const Eigen::Vector3d robot = robotState();
  LandmarkInfo& info = landmarks_[index];
  info.views.push_back({models::pointFromMeasurement<double>(robot, z),
                        models::transducerPosition<double>(robot, cylinderViewOffset()), travel_,
                        variance});
  info.viewVarianceSum += variance;
  // Sightings placed with the pose estimates of their time agree with each other only as far
  // as the robot has not drifted between them: with cylinder_fit_travel_m the fit uses those
  // of the last stretch of travel (a pass by the landmark), not a drifted earlier pass.
  if (options_.cylinderFitTravelM > 0)
  {
    const double oldest = travel_ - options_.cylinderFitTravelM;
    auto stale = std::find_if(info.views.begin(), info.views.end(),
                              [&](const CylinderView& v) { return v.travel >= oldest; });
    for (auto v = info.views.begin(); v != stale; ++v) info.viewVarianceSum -= v->variance;
    info.views.erase(info.views.begin(), stale);
  }
  // Bounded memory and fitting time: past 64 sightings every other one goes (the span they
  // cover stays).
  if (info.views.size() > 64)
  {
    std::vector<CylinderView> thinned;
    info.viewVarianceSum = 0;
    for (std::size_t k = 0; k < info.views.size(); k += 2)
    {
      thinned.push_back(info.views[k]);
      info.viewVarianceSum += info.views[k].variance;
    }
    info.views = std::move(thinned);
  }
}

void EkfSlamFilter::refitRadius(std::size_t index)
{
  LandmarkInfo& info = landmarks_[index];
  if (info.views.empty()) return;
  const Vector2 centre = landmarkState(index);
  const double sigma = std::sqrt(info.viewVarianceSum / double(info.views.size()));
  const CylinderFit fit = fitCylinder(info.views, centre, sigma, degToRad(options_.cylinderMinSpanDeg),
                                      options_.cylinderMaxRadiusM);
  if (!pointReadings())
  {
    applyRadiusFit(index, fit);
    return;
  }
  info.sightingsFit = fit;
  chooseReadingsRadius(index);
}

void EkfSlamFilter::applyRadiusFit(std::size_t index, const CylinderFit& fit)
{
  LandmarkInfo& info = landmarks_[index];
  info.meanViewDirection = fit.meanDirection;
  if (!fit.trusted) return;
  info.radiusTrusted = true;
  // The state's centre was estimated with the old radius: the same predicted surface points
  // (in the least-squares sense over the sightings) with the new one.
  const Vector2 shift = -(fit.radius - info.radius) * fit.meanDirection;
  const std::size_t offset = landmarkOffset(index);
  m_xkk[offset] += shift.x();
  m_xkk[offset + 1] += shift.y();
  // The first estimate stays: first-estimates Jacobians keep one linearisation point per
  // landmark (moving it would let them gain information about the unobservable directions).
  info.radius = fit.radius;
  info.radiusSigma = fit.radiusSigma;
}

namespace
{
/// Bounded memory and fitting time for a cylinder's readings: past this many, every other one
/// goes. Each reading holds millimetres of the radius only through how its direction turns,
/// so a pass by a pole needs its hundreds of readings, not a thinned few (a fit to 64 of them
/// scattered the radius of home_like's table legs by +-1 cm, all of a pass's by 0.3 mm).
constexpr std::size_t kMaxCylinderRanges = 1024;
/// A cylinder whose sightings' fit puts its radius more than this many of the fit's sigmas
/// above 0 is thick (a column, not a pole or a table leg): with point_updates = readings its
/// radius is the sightings' fit (chooseReadingsRadius). Column seeds 1-10 (a 0.2 m column,
/// sightings' sigma 7-9 mm), reading_chi2_probability = 0.99, EKF ATE median: ranges' fit
/// always 11.4 mm (radius 0.174-0.199 m); sightings' above 3 / 5 sigma 3.2 / 2.9 mm. home_like
/// (table legs of 25 mm, a plant stand of 0.12 m): 2.1 mm with the ranges' fit always, 3.7 / 2.2
/// mm above 3 / 5 sigma, 3.1 mm with the sightings' always (legs fitted 24-46 mm against the
/// ranges' 25-27 mm).
constexpr double kThickCylinderSigmas = 5.0;
}  // namespace

void EkfSlamFilter::addCylinderRange(std::size_t index, const Vector2& transducer, double range,
                                     double variance)
{
  LandmarkInfo& info = landmarks_[index];
  info.ranges.push_back({transducer, range, travel_, variance});
  // No cylinder_fit_travel_m window (the sightings' against drift between passes): the
  // readings are placed with poses the readings themselves keep consistent, and the radius
  // needs all of them (home_like seeds 1-10, point_updates = readings: a 5 m window ATE 4.1 mm,
  // NEES 8.9; the whole run 2.4 mm, NEES 3.2).
  if (info.ranges.size() > kMaxCylinderRanges)
  {
    std::vector<CylinderRange> thinned;
    for (std::size_t k = 0; k < info.ranges.size(); k += 2) thinned.push_back(info.ranges[k]);
    info.ranges = std::move(thinned);
  }
}

void EkfSlamFilter::refitRadiusToRanges(std::size_t index)
{
  LandmarkInfo& info = landmarks_[index];
  if (info.ranges.empty()) return;
  info.rangesFit = fitCylinderToRanges(info.ranges, landmarkState(index), options_.cylinderRadiusPriorStdM,
                                       degToRad(options_.cylinderMinSpanDeg), options_.cylinderMaxRadiusM,
                                       options_.cylinderReadingsMaxSigmaM);
  chooseReadingsRadius(index);
}

void EkfSlamFilter::chooseReadingsRadius(std::size_t index)
{
  LandmarkInfo& info = landmarks_[index];
  const CylinderFit& sightings = info.sightingsFit;
  const CylinderFit& ranges = info.rangesFit;
  // Before any range is fitted the sightings' fit is all there is; a thick cylinder's radius
  // is the sightings'.
  const bool thick = sightings.trusted && sightings.radius > kThickCylinderSigmas * sightings.radiusSigma;
  const bool useSightings = info.ranges.empty() || (sightings.trusted && (!ranges.trusted || thick));
  info.radiusFromSightings = useSightings;
  applyRadiusFit(index, useSightings ? sightings : ranges);
}

Matrix2 EkfSlamFilter::radiusCovariance(std::size_t index) const
{
  const LandmarkInfo& info = landmarks_[index];
  if (!cylinders() || info.type != results::LandmarkType::Point || info.views.empty()) return Matrix2::Zero();
  const Eigen::Vector3d robot = robotState();
  const Vector2 toRobot = models::transducerPosition<double>(robot, cylinderViewOffset()) - landmarkState(index);
  if (toRobot.norm() < 1e-9) return Matrix2::Zero();
  // The surface point seen from direction u is c + r u. With the radius fitted, its error
  // dr moves it along u; before, the centre holds what the sightings (mean direction u_bar)
  // saw, c + r u_bar, and an unknown r (prior sigma) moves the point by r (u - u_bar).
  const Vector2 u = toRobot.normalized();
  const Vector2 d = info.radiusTrusted ? u : Vector2(u - info.meanViewDirection);
  const double sigma = info.radiusTrusted ? info.radiusSigma : options_.cylinderRadiusPriorStdM;
  const Eigen::Rotation2Dd toRobotFrame(-robot.z());
  const Vector2 dRobot = toRobotFrame * d;
  return sigma * sigma * dRobot * dRobot.transpose();
}

double EkfSlamFilter::radiusRangeVariance(std::size_t index, const Vector2& sensor) const
{
  const LandmarkInfo& info = landmarks_[index];
  // A saved map's radius is used as it is until a fit of this run is trusted.
  if (!cylinders() || info.type != results::LandmarkType::Point || (info.savedRadius && !info.radiusTrusted))
    return 0.0;
  const Vector2 toSensor = sensor - landmarkState(index);
  if (toSensor.norm() < 1e-9) return 0.0;
  const Vector2 u = toSensor.normalized();
  if (!info.radiusTrusted)
  {
    // Before a fit the centre holds c + r u_bar (what was seen, mean view direction u_bar) for
    // an unknown r (prior sigma), so the range |c - s| - r errs by r (1 - u . u_bar).
    const double along = 1.0 - u.dot(info.meanViewDirection);
    return std::pow(options_.cylinderRadiusPriorStdM * along, 2);
  }
  // The ranges' own fit: its uncertainty is these readings' information, not noise added to
  // them.
  if (!info.radiusFromSightings) return 0.0;
  // The sightings' radius errs by dr alike for every reading of the landmark, which a
  // variance per reading lets the readings average away. As the features' covariance
  // (point_correlation_travel_m), it is multiplied by the number of the landmark's readings
  // within that travel, this one included: they count as one. Column seeds 1-10,
  // reading_chi2_probability = 0.99, every radius the sightings': EKF ATE median 5.8 mm,
  // NEES 8.3 with the radius taken as exact; 4.1 mm, NEES 3.5 with its variance on each
  // reading; 2.1 mm, NEES 1.5 counted over 1 m.
  double count = 1;
  if (options_.pointCorrelationTravelM > 0)
    for (const CylinderRange& r : info.ranges) count += r.travel >= travel_ - options_.pointCorrelationTravelM;
  return count * info.radiusSigma * info.radiusSigma;
}

void EkfSlamFilter::updateRadii(const AssociationProblem& problem, const JcbbResult& result,
                                std::size_t ownMeasurements)
{
  for (std::size_t i = 0; i < std::min(ownMeasurements, result.pairing.size()); ++i)
  {
    const Measurement& m = problem.measurements()[i];
    if (!result.pairing[i] || m.type != results::LandmarkType::Point) continue;
    const std::size_t j = problem.predictions()[*result.pairing[i]].landmark;
    addCylinderView(j, m.z, 0.5 * m.covariance.trace());
    refitRadius(j);
  }
}

}  // namespace sonarslam::slam
