// EkfSlamFilter: landmarks updated with raw readings (point_updates = readings,
// line_updates = readings), each gated and paired on its own, and the walls' openings and
// lost walls those readings reveal.

#include <sonarslam/core/angle.h>
#include <sonarslam/core/measurement_models.h>
#include "slam/chi_square.h"
#include "slam/ekf_slam_filter.h"
#include "slam/wall_anchor.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace sonarslam::slam
{
bool EkfSlamFilter::pointReadings() const
{
  return options_.usePoints && options_.pointUpdates == PointUpdates::Readings;
}

bool EkfSlamFilter::pointUpdatedByReadings(std::size_t index) const
{
  if (!pointReadings()) return false;
  // The radius its state stands with: a trusted fit of this run or a saved map's.
  const double largest = options_.pointReadingsMaxRadiusM;
  return !(largest > 0 && stateRadius(index).first > largest);
}

double EkfSlamFilter::readingCorrelationFactor(std::size_t index) const
{
  const double window = options_.pointReadingCorrelationTravelM;
  if (!(window > 0)) return 1.0;
  const auto& recent = landmarks_[index].recentReadingTravel;
  return 1.0 + double(std::count_if(recent.begin(), recent.end(), [&](double t) { return travel_ - t < window; }));
}

bool EkfSlamFilter::lineReadings() const
{
  return options_.useLines && options_.lineUpdates == LineUpdates::Readings;
}

std::vector<bool> EkfSlamFilter::wallSensorsUsed(const detect::StepFeatures& features,
                                                 std::size_t ownMeasurements) const
{
  // The step's own measurements are its point features (when used), then its line features.
  const std::size_t firstLine = options_.usePoints ? features.points.size() : 0;
  std::vector<bool> used;
  for (std::size_t k = 0; k < updates_.size(); ++k)
  {
    const std::size_t i = updatePairs_[k].first;
    if (updates_[k].measurement.type != results::LandmarkType::Line || i >= ownMeasurements || i < firstLine)
      continue;
    const detect::LineFeature& line = features.lines.at(i - firstLine);
    for (std::size_t sensor : {line.clockwiseSensor, line.middleSensor, line.counterClockwiseSensor})
    {
      if (sensor >= used.size()) used.resize(sensor + 1, false);
      used[sensor] = true;
    }
  }
  return used;
}

PredictedRange EkfSlamFilter::predictReading(std::size_t index, const detect::RangeReading& reading) const
{
  const Vector2 mount(reading.transducer.x, reading.transducer.y);
  const bool first = options_.jacobians == JacobianPoint::FirstEstimates;
  PredictedRange p;
  if (landmarks_[index].type == results::LandmarkType::Line)
  {
    // In the filter frame, then by the state's entries (the wall about its anchor).
    const Vector2 line = landmarkState(index);
    const Vector2 linearisation = first ? unanchored(landmarks_[index].firstEstimate, landmarks_[index].anchor) : line;
    p = first ? predictWallRangeLinearisedAt(robotState(), line, mount, predictedRobot_, linearisation)
              : predictWallRange(robotState(), line, mount);
    p.dhByLandmark *= anchorJacobian(index, linearisation.y());
  }
  else
  {
    const double radius = landmarks_[index].radius;  // 0 unless point_model = cylinder fitted one
    // First estimates: the landmark at its first estimate, the robot at this step's prediction.
    p = first ? predictRangeLinearisedAt(robotState(), landmarkState(index), mount, radius, predictedRobot_,
                                         landmarks_[index].firstEstimate)
              : predictRange(robotState(), landmarkState(index), mount, radius);
  }
  if (options_.jacobians == JacobianPoint::ObservabilityConstrained)
    constrainToObservable(index, p.dhByRobot, p.dhByLandmark);
  // What the sonar reads of the geometric range d: d (1 + k).
  const double scale = 1.0 + m_xkk[kRangeScaleError];
  p.dhByRangeScale = p.h;
  p.h *= scale;
  p.dhByRobot *= scale;
  p.dhByLandmark *= scale;
  return p;
}

namespace
{
/// h P h^T over the six state entries a range reading of landmark offset `a` depends on
/// (robot x, y, theta, the range scale error and the landmark's two), against those of
/// landmark offset `b`.
double rangeCovariance(const StateCovarianceRef& P, const PredictedRange& ha, std::size_t a,
                       const PredictedRange& hb, std::size_t b, std::size_t rangeScale)
{
  Eigen::Matrix<double, 1, 6> ra, rb;
  ra << ha.dhByRobot, ha.dhByRangeScale, ha.dhByLandmark;
  rb << hb.dhByRobot, hb.dhByRangeScale, hb.dhByLandmark;
  const auto k = Eigen::Index(rangeScale);
  const Eigen::Index ia[6] = {0, 1, 2, k, Eigen::Index(a), Eigen::Index(a + 1)};
  const Eigen::Index ib[6] = {0, 1, 2, k, Eigen::Index(b), Eigen::Index(b + 1)};
  double s = 0;
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 6; ++c) s += ra[r] * P(ia[r], ib[c]) * rb[c];
  return s;
}
}  // namespace

std::optional<EkfSlamFilter::ReadingPairing> EkfSlamFilter::pairReading(std::size_t readingIndex,
                                                                        const detect::RangeReading& r,
                                                                        std::size_t mapped,
                                                                        std::optional<std::size_t>* gateRefusedWall) const
{
  // No echo: a range at the ring's maximum (a driver's clipped value) or below its minimum.
  if (!(r.range >= r.minRange && r.range < r.maxRange)) return std::nullopt;
  const Eigen::Vector3d robot = robotState();
  const Vector2 s = models::transducerPosition<double>(robot, Vector2(r.transducer.x, r.transducer.y));
  const double axis = robot.z() + r.transducer.phi, half = 0.5 * r.aperture;
  const auto inCone = [&](const Vector2& direction) {
    return std::abs(angleDifference(std::atan2(direction.y(), direction.x()), axis)) <= half;
  };
  // One range: its own 1-dof gate, not the features' 2-dof one: a wall's
  // (reading_chi2_probability) or a point landmark's (point_reading_chi2_probability).
  const double wallGate = chiSquareQuantile(options_.readingChi2Probability, 1);
  const double pointGate = chiSquareQuantile(options_.pointReadingChi2Probability, 1);
  const double readingVariance = r.rangeStd * r.rangeStd;
  const auto P = m_pkk.asEigen();
  // What the beam reaches: the mapped walls heard (one whose normal through the transducer
  // lies within the wall lobe of the axis, a specular echo heard farther off the axis than the
  // cone's aperture, with its foot within the wall's seen extent) and the point landmarks in
  // the cone within reach. The echo is the nearest one's; it pairs when that one may be
  // updated with readings, fits, and nothing else there fits (ambiguous).
  std::optional<ReadingPairing> nearest;
  double nearestRange = std::numeric_limits<double>::infinity();
  bool nearestUpdatable = false;
  std::size_t compatible = 0;
  const auto consider = [&](std::size_t j, double modelStd, bool updatable, double correlated) {
    const PredictedRange h = predictReading(j, r);
    const std::size_t offset = landmarkOffset(j);
    const double radiusVariance = radiusRangeVariance(j, s);
    const double variance = correlated * (readingVariance + modelStd * modelStd) + radiusVariance;
    const double varianceAlone = readingVariance + modelStd * modelStd + radiusVariance;
    const double widening = matchWidening(j, h);
    const double S = rangeCovariance(P, h, offset, h, offset, kRangeScaleError) + variance + widening;
    const double nu = r.range - h.h;
    // The gate's variance: the innovation's own, or the update's counted one (point_reading_gate).
    const double gated = options_.pointReadingGate == PointReadingGate::Own ? S - variance + varianceAlone : S;
    // In units of its gate: below 1 it passes.
    const double distance =
        nu * nu / gated / (landmarks_[j].type == results::LandmarkType::Point ? pointGate : wallGate);
    // Too unsure of this surface to tell which one the echo came from (max_pairing_sigma_m),
    // unless this step's accepted local-map match recognised the wall together with others
    // (the widening is then the match's, local_match_gates_wall_readings), as a feature the
    // match pairs is exempt in chooseUpdates.
    if (options_.maxPairingSigmaM > 0 && widening == 0 && !(std::sqrt(S) <= options_.maxPairingSigmaM))
      updatable = false;
    compatible += updatable && distance < 1.0;
    if (h.h < nearestRange)
    {
      nearest = ReadingPairing{readingIndex, j, variance, radiusVariance, varianceAlone, distance};
      nearestRange = h.h;
      nearestUpdatable = updatable;
    }
  };
  const double lobe = std::max(half, r.wallLobe);
  for (std::size_t j = 0; j < mapped; ++j)
  {
    if (landmarks_[j].type == results::LandmarkType::Line)
    {
      // A beam from behind the face does not hear it (office seed 9: readings from south of
      // a desk of something beyond it, paired with the desk's north face, turned the face by
      // 3.5 degrees and the robot's heading with it).
      if (lineReadings() && !onSeenSide(j, s)) continue;
      const Vector2 line = landmarkState(j);
      const Vector2 normal(std::cos(line.y()), std::sin(line.y()));
      const double signedDistance = line.x() - s.dot(normal);  // from s along the normal
      const Vector2 towards = signedDistance >= 0 ? normal : Vector2(-normal);
      if (std::abs(angleDifference(std::atan2(towards.y(), towards.x()), axis)) > lobe) continue;
      const Vector2 foot = s + signedDistance * normal;
      // reading_extent_gap_m: a reading's foot beyond the heard extent by more is another wall's
      // (or none mapped yet); line features pair across line_extent_gap_m and grow the extent.
      const double beyond = gapAlongLine(landmarks_[j].extent, Segment{foot, foot}, line);
      if (beyond > options_.readingExtentGapM.value_or(options_.lineExtentGapM)) continue;
      // reading_beyond_extent: beyond it, with the extent's nearer end in the beam, the echo
      // may be the end's (a face's convex edge), long by about e^2 / 2d and inside the gate
      // (office walls only: desk faces' ends grew their extents reading by reading).
      if (beyond > 0 && options_.readingBeyondExtent == ReadingBeyondExtent::EndOutOfBeam)
      {
        const Segment& heard = landmarks_[j].extent;
        const Vector2& end = (heard.a - foot).squaredNorm() < (heard.b - foot).squaredNorm() ? heard.a : heard.b;
        if (inCone(end - s)) continue;
      }
      if (lineReadings())
        consider(j, options_.wallRangeStdM, true, 1.0);
      else if (std::abs(signedDistance) < nearestRange)
      {
        // A wall only hides the point landmarks behind it.
        nearest.reset();
        nearestRange = std::abs(signedDistance);
        nearestUpdatable = false;
      }
    }
    else
    {
      const Vector2 d = landmarkState(j) - s;
      if (!inCone(d) || d.norm() >= r.maxRange) continue;
      // One its features update still hides what lies behind it.
      if (pointReadings())
        consider(j, options_.pointRangeStdM, pointUpdatedByReadings(j), readingCorrelationFactor(j));
      else if (const PredictedRange h = predictReading(j, r); h.h < nearestRange)
      {
        // A point landmark hides the walls behind it.
        nearest.reset();
        nearestRange = h.h;
        nearestUpdatable = false;
      }
    }
  }
  if (gateRefusedWall && nearest && nearestUpdatable && !(nearest->distance < 1.0) &&
      landmarks_[nearest->landmark].type == results::LandmarkType::Line)
    *gateRefusedWall = nearest->landmark;
  if (!nearest || !nearestUpdatable || !(nearest->distance < 1.0) || compatible > 1) return std::nullopt;
  return nearest;
}

bool EkfSlamFilter::onSeenSide(std::size_t index, const Vector2& position) const
{
  const Vector2& facing = landmarks_[index].facing;
  if (facing.isZero()) return true;
  const Vector2 line = landmarkState(index);
  const Vector2 normal(std::cos(line.y()), std::sin(line.y()));
  // The signed distance from the wall along its normal, and the seen side's sign of it.
  return (position.dot(normal) - line.x()) * normal.dot(facing) > 0;
}

Segment EkfSlamFilter::wallFootprint(std::size_t index, const detect::RangeReading& r) const
{
  const Eigen::Vector3d robot = robotState();
  const Vector2 s = models::transducerPosition<double>(robot, Vector2(r.transducer.x, r.transducer.y));
  const Vector2 line = landmarkState(index);
  const Vector2 normal(std::cos(line.y()), std::sin(line.y())), tangent(-normal.y(), normal.x());
  const double signedDistance = line.x() - s.dot(normal);
  const Vector2 towards = signedDistance >= 0 ? normal : Vector2(-normal);
  const double d = std::abs(signedDistance);
  const Vector2 foot = s + signedDistance * normal;
  // Along the wall from the foot to where the cone's two edge rays meet it (a ray that runs
  // along the wall or away from it is taken to the ring's maximum range).
  double lo = 0, hi = 0;
  const double axis = robot.z() + r.transducer.phi;
  for (const double edge : {-0.5 * r.aperture, 0.5 * r.aperture})
  {
    const Vector2 u(std::cos(axis + edge), std::sin(axis + edge));
    const double c = u.dot(towards);
    const double reach = c * r.maxRange > d ? d / c : r.maxRange;
    const double along = (s + reach * u - foot).dot(tangent);
    lo = std::min(lo, along);
    hi = std::max(hi, along);
  }
  return Segment{foot + lo * tangent, foot + hi * tangent};
}

bool EkfSlamFilter::normalInCone(std::size_t index, const detect::RangeReading& r) const
{
  const Eigen::Vector3d robot = robotState();
  const Vector2 s = models::transducerPosition<double>(robot, Vector2(r.transducer.x, r.transducer.y));
  const Vector2 towards = wallFoot(index, r) - s;
  return std::abs(angleDifference(std::atan2(towards.y(), towards.x()), robot.z() + r.transducer.phi)) <=
         0.5 * r.aperture;
}

Vector2 EkfSlamFilter::wallFoot(std::size_t index, const detect::RangeReading& r) const
{
  const Vector2 s = models::transducerPosition<double>(robotState(), Vector2(r.transducer.x, r.transducer.y));
  const Vector2 line = landmarkState(index);
  const Vector2 normal(std::cos(line.y()), std::sin(line.y()));
  return s + (line.x() - s.dot(normal)) * normal;
}

bool EkfSlamFilter::followsRefusedBeam(std::size_t index, std::size_t sensor, const Segment& footprint,
                                       bool refused)
{
  const Vector2 line = landmarkState(index);
  const Vector2 tangent(-std::sin(line.y()), std::cos(line.y()));
  const auto interval = [&](const Segment& a) {
    const double u = a.a.dot(tangent), v = a.b.dot(tangent);
    return std::pair{std::min(u, v), std::max(u, v)};
  };
  const auto [lo, hi] = interval(footprint);
  auto& beams = landmarks_[index].refusedBeams;
  bool follows = false;
  for (auto it = beams.begin(); it != beams.end(); ++it)
  {
    if (it->first != sensor) continue;
    const auto [rlo, rhi] = interval(it->second);
    follows = std::max(lo, rlo) <= std::min(hi, rhi);
    beams.erase(it);
    break;
  }
  if (refused) beams.emplace_back(sensor, footprint);
  return follows;
}

bool EkfSlamFilter::nearOpening(std::size_t index, const Segment& footprint, const Vector2& foot) const
{
  const Vector2 line = landmarkState(index);
  // Only a reading that would carry the wall on past its seen extent.
  if (gapAlongLine(landmarks_[index].extent, Segment{foot, foot}, line) <= 0) return false;
  for (const Segment& opening : landmarks_[index].openings)
    if (gapAlongLine(opening, footprint, line) < options_.wallOpeningMarginM) return true;
  return false;
}

void EkfSlamFilter::addOpening(std::size_t index, const Segment& footprint)
{
  const Vector2 line = landmarkState(index);
  Segment joined = projectedOntoLine(footprint, line);
  auto& openings = landmarks_[index].openings;
  for (auto it = openings.begin(); it != openings.end();)
    if (gapAlongLine(*it, joined, line) <= 0)
    {
      joined = grownExtent(joined, *it, line);
      it = openings.erase(it);
    }
    else
      ++it;
  openings.push_back(joined);
}

void EkfSlamFilter::recordLostWallReading(std::size_t index, const detect::RangeReading& r)
{
  // The gate with the robot's covariance widened as the local match widens it (processStep):
  // a reading that fails even this one is another surface's (a wall read through one not yet
  // mapped, a person), not the sign of a drifted pose.
  const PredictedRange h = predictReading(index, r);
  const std::size_t offset = landmarkOffset(index);
  const double sxy = options_.localMatchSigmaXyM, sth = degToRad(options_.localMatchSigmaThetaDeg);
  const double S = rangeCovariance(m_pkk.asEigen(), h, offset, h, offset, kRangeScaleError) +
                   r.rangeStd * r.rangeStd + options_.wallRangeStdM * options_.wallRangeStdM +
                   (h.dhByRobot[0] * h.dhByRobot[0] + h.dhByRobot[1] * h.dhByRobot[1]) * sxy * sxy +
                   h.dhByRobot[2] * h.dhByRobot[2] * sth * sth;
  const double nu = r.range - h.h;
  if (!(nu * nu / S < chiSquareQuantile(options_.readingChi2Probability, 1))) return;
  LandmarkInfo& wall = landmarks_[index];
  const double gap = 0.5 * options_.localMatchLostWallTravelM;
  if (!wall.lostSinceTravel || travel_ - wall.lostLastTravel > gap) wall.lostSinceTravel = travel_;
  wall.lostLastTravel = travel_;
}

void EkfSlamFilter::growCovarianceForLostWalls()
{
  // SlamOptions::lostWallsSigmaXyM: walls that lost the robot together show its drift.
  if (!lineReadings() || !(options_.localMatchLostWallTravelM > 0) ||
      !(options_.lostWallsSigmaXyM > 0 || options_.lostWallsSigmaThetaDeg > 0))
    return;
  std::vector<std::size_t> lost;
  for (std::size_t j : localGroup())
    if (landmarks_[j].type == results::LandmarkType::Line && wallLost(j)) lost.push_back(j);
  if (lost.empty() || lost.size() < std::size_t(options_.localMatchMinPairings)) return;
  auto P = m_pkk.asEigen();
  const double sxy = options_.lostWallsSigmaXyM, sth = degToRad(options_.lostWallsSigmaThetaDeg);
  P(0, 0) += sxy * sxy;
  P(1, 1) += sxy * sxy;
  P(2, 2) += sth * sth;
  for (std::size_t j : lost) landmarks_[j].lostSinceTravel.reset();
  ++lostWallGrowths_;
}

bool EkfSlamFilter::wallLost(std::size_t index) const
{
  const LandmarkInfo& wall = landmarks_[index];
  const double travel = options_.localMatchLostWallTravelM;
  return travel > 0 && wall.lostSinceTravel && wall.lostLastTravel - *wall.lostSinceTravel >= travel &&
         travel_ - wall.lostLastTravel <= 0.5 * travel;
}

void EkfSlamFilter::updateWithReadings(const detect::StepFeatures& features,
                                       const std::vector<bool>& wallSensor, std::size_t mapped,
                                       StepReport& report)
{
  const std::string where = "step " + std::to_string(features.step);
  std::vector<ReadingPairing> pairs;
  for (std::size_t k = 0; k < features.readings.size(); ++k)
  {
    const detect::RangeReading& r = features.readings[k];
    if (!std::isfinite(r.range) || !(r.rangeStd > 0) || !std::isfinite(r.rangeStd) ||
        !std::isfinite(r.transducer.x) || !std::isfinite(r.transducer.y) ||
        !std::isfinite(r.transducer.phi) || !(r.aperture > 0) || !(r.maxRange > r.minRange))
      throw std::invalid_argument(where + " reading " + std::to_string(k) +
                                  ": range, sigma, transducer pose, aperture or range limits "
                                  "are not finite and positive");
    if (r.sensor < wallSensor.size() && wallSensor[r.sensor]) continue;  // the wall's
    // A reading is the first echo inside its beam: the wall's perpendicular range only where
    // the wall is flat across the beam's footprint. One that fails the gate says the wall
    // there is not the mapped plane (a door recess, an object in front, a door frame); the
    // transducer's next reading, whose beam covers the same stretch, is not trusted either.
    // pioneer_office's framed doors have jambs 4 cm proud of the corridor wall: between
    // readings of the recess 12 cm long (refused) the jambs' readings, 2-4 cm short, passed
    // the gate (about 1 cm sigma) and each turned the heading by up to 0.5 degrees (seeds 1
    // and 9, steps 372-394 and 730-740). A stray echo costs one reading of that transducer.
    std::optional<std::size_t> refusedWall;
    const auto p = pairReading(k, r, mapped, &refusedWall);
    bool afterRefusal = false;
    if (p && landmarks_[p->landmark].type == results::LandmarkType::Line)
    {
      const Segment footprint = wallFootprint(p->landmark, r);
      afterRefusal = followsRefusedBeam(p->landmark, r.sensor, footprint, false);
      // Carrying the wall on past its seen extent, recognised by this step's accepted local
      // match: a drifted pose, not a missing face, is what refused the last reading
      // (SlamOptions::localMatchLiftsRefusalHold).
      if (afterRefusal && options_.localMatchLiftsRefusalHold &&
          std::find(matchedWalls_.begin(), matchedWalls_.end(), p->landmark) != matchedWalls_.end())
      {
        const Vector2 foot = wallFoot(p->landmark, r);
        const LandmarkInfo& wall = landmarks_[p->landmark];
        if (gapAlongLine(wall.extent, Segment{foot, foot}, landmarkState(p->landmark)) > 0) afterRefusal = false;
      }
      // Near an opening the first echo may be its edge or jamb (SlamOptions::wallOpeningDepthM).
      if (options_.wallOpeningDepthM > 0 && nearOpening(p->landmark, footprint, wallFoot(p->landmark, r)))
        afterRefusal = true;
    }
    if (refusedWall)
    {
      if (options_.localMatchLostWallTravelM > 0) recordLostWallReading(*refusedWall, r);
      const Segment footprint = wallFootprint(*refusedWall, r);
      followsRefusedBeam(*refusedWall, r.sensor, footprint, true);
      // Long, with the wall's normal inside the cone (where a face there is heard for sure):
      // the echo came from behind the face, so the face is not there across this beam.
      if (options_.wallOpeningDepthM > 0 && normalInCone(*refusedWall, r) &&
          r.range - predictReading(*refusedWall, r).h >= options_.wallOpeningDepthM)
        addOpening(*refusedWall, footprint);
    }
    if (p && !afterRefusal) pairs.push_back(*p);
  }
  // Jointly compatible: the stacked innovations against their joint covariance (readings of
  // one step share the robot's error), gated at reading_chi2_probability with m dof (with the
  // features' joint_chi2_probability a lone reading would meet a second, tighter 1-dof gate).
  // While the set fails the joint gate, the least compatible pairing leaves it.
  while (!pairs.empty())
  {
    const std::size_t m = pairs.size();
    std::vector<PredictedRange> h;
    Eigen::VectorXd nu(m);
    for (std::size_t a = 0; a < m; ++a)
    {
      h.push_back(predictReading(pairs[a].landmark, features.readings[pairs[a].reading]));
      nu[Eigen::Index(a)] = features.readings[pairs[a].reading].range - h[a].h;
    }
    Eigen::MatrixXd S(m, m);
    const auto P = m_pkk.asEigen();
    for (std::size_t a = 0; a < m; ++a)
      for (std::size_t b = 0; b <= a; ++b)
        S(Eigen::Index(a), Eigen::Index(b)) = S(Eigen::Index(b), Eigen::Index(a)) =
            rangeCovariance(P, h[a], landmarkOffset(pairs[a].landmark), h[b],
                            landmarkOffset(pairs[b].landmark), kRangeScaleError) +
            (a == b ? pairs[a].variance : 0.0) + matchWidening(pairs[a].landmark, h[a], pairs[b].landmark, h[b]);
    const Eigen::LDLT<Eigen::MatrixXd> factor(S);
    if (factor.info() == Eigen::Success && factor.isPositive() &&
        nu.dot(factor.solve(nu)) < chiSquareQuantile(options_.readingChi2Probability, int(m)))
      break;
    pairs.erase(std::max_element(pairs.begin(), pairs.end(), [](const auto& x, const auto& y) {
      return x.distance < y.distance;
    }));
  }
  // One scalar update per reading, each linearised at the state the earlier ones left.
  std::vector<std::size_t> refit;  // the cylinders the readings updated
  auto P = m_pkk.asEigen();
  const auto n = Eigen::Index(m_xkk.size());
  for (const ReadingPairing& pair : pairs)
  {
    const detect::RangeReading& r = features.readings[pair.reading];
    const PredictedRange h = predictReading(pair.landmark, r);
    const auto offset = Eigen::Index(landmarkOffset(pair.landmark));
    // a = P H^T (H has six non-zeros), S = H P H^T + R.
    const auto k = Eigen::Index(kRangeScaleError);
    const Eigen::VectorXd a = P.leftCols<3>() * h.dhByRobot.transpose() + P.col(k) * h.dhByRangeScale +
                              P.middleCols<2>(offset) * h.dhByLandmark.transpose();
    double S = h.dhByRobot.dot(a.head<3>()) + h.dhByRangeScale * a[k] +
               h.dhByLandmark.dot(a.segment<2>(offset)) + pair.variance;
    if (!(S > 0) || !std::isfinite(S))
      throw DivergenceError(where + ": a range reading's innovation variance is not positive");
    const double nu = r.range - h.h;
    const double boundAlone = 2 * std::sqrt(S - pair.variance + pair.varianceAlone);
    // Huber's weight (reading_huber_sigmas): beyond k sigma the reading counts for less.
    if (const double huber = options_.readingHuberSigmas; huber > 0 && std::abs(nu) > huber * std::sqrt(S))
      S *= std::abs(nu) / (huber * std::sqrt(S));
    // A cylinder's radius is fitted to the readings that update it: where the transducer was
    // (before this update moves the robot) and the geometric range read.
    if (!frozen_ && cylinders() && landmarks_[pair.landmark].type == results::LandmarkType::Point)
    {
      const double scale = 1.0 + m_xkk[kRangeScaleError];
      addCylinderRange(pair.landmark,
                       models::transducerPosition<double>(robotState(), Vector2(r.transducer.x, r.transducer.y)),
                       r.range / scale, (pair.variance - pair.radiusVariance) / (scale * scale));
      if (std::find(refit.begin(), refit.end(), pair.landmark) == refit.end()) refit.push_back(pair.landmark);
    }
    // The walls' directions before this update, for their turn about themselves below.
    const std::vector<double> alphaBefore = lineDirections();
    // x += K nu with K = a / S; P -= K S K^T = c c^T with c = a / sqrt(S): element (i, j)
    // subtracts c_i c_j, the same product as (j, i), so P stays exactly symmetric (for this
    // optimal gain the update equals Joseph's form (I - K H) P (I - K H)^T + K R K^T).
    for (Eigen::Index i = 0; i < n; ++i) m_xkk[std::size_t(i)] += a[i] * (nu / S);
    const Eigen::VectorXd c = a / std::sqrt(S);
    P.noalias() -= c * c.transpose();
    turnWallsAboutThemselves(alphaBefore);
    OnNormalizeStateVector();
    LandmarkInfo& info = landmarks_[pair.landmark];
    info.lostSinceTravel.reset();  // its readings are taken again
    ++info.observations;
    if (info.seenSteps.empty() || info.seenSteps.back() != step_) info.seenSteps.push_back(step_);
    info.lastSeenTravel = travel_;
    results::Innovation record{step_, time_, info.id, info.type, Vector2(nu, 0.0), Vector2(2 * std::sqrt(S), 0.0)};
    record.components = 1;
    record.bound2SigmaAlone = Vector2(boundAlone, 0.0);
    report.innovations.push_back(record);
    // What the smoother needs to use the same measurement (readings.csv).
    report.readings.push_back({step_, time_, info.id, info.type, r.transducer, r.range, std::sqrt(pair.variance)});
    if (info.type == results::LandmarkType::Point)
    {
      ++report.pointUpdates;
      if (const double window = options_.pointReadingCorrelationTravelM; window > 0)
      {
        info.recentReadingTravel.push_back(travel_);
        while (!info.recentReadingTravel.empty() && travel_ - info.recentReadingTravel.front() >= window)
          info.recentReadingTravel.pop_front();
      }
      continue;
    }
    ++report.lineUpdates;
    // The echo came from the foot of the transducer's normal on the wall: seen wall.
    const Vector2 line = landmarkState(pair.landmark);
    const Vector2 normal(std::cos(line.y()), std::sin(line.y()));
    const Vector2 t = models::transducerPosition<double>(robotState(), Vector2(r.transducer.x, r.transducer.y));
    const Vector2 foot = t + (line.x() - t.dot(normal)) * normal;
    info.extent = grownExtent(info.extent, Segment{foot, foot}, line);
  }
  // The rank-one updates keep P exactly as symmetric as they found it, but the prediction and
  // a new landmark's initialisation (MRPT's products F P F^T, J P J^T) leave it asymmetric at
  // rounding level, which MRPT's own update clears by writing its upper triangle to both. With
  // every landmark updated by readings no MRPT update runs, so do the same here.
  if (!pairs.empty()) P.triangularView<Eigen::StrictlyLower>() = P.transpose();
  for (std::size_t j : refit) refitRadiusToRanges(j);
}

}  // namespace sonarslam::slam
