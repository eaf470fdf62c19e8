#include <sonarslam/core/angle.h>
#include <sonarslam/core/measurement_models.h>
#include "slam/chi_square.h"
#include "slam/divergence_guard.h"
#include "slam/ekf_slam_filter.h"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <tuple>

namespace sonarslam::slam
{
namespace
{
Eigen::Vector2d toVector(const Point2& p) { return {p.x, p.y}; }

/// The wall (rho, alpha) of the state entries `y` written about the anchor `a`
/// (LandmarkInfo::anchor): n(alpha) . x = y_rho + n(alpha) . a.
Vector2 unanchored(const Vector2& y, const Vector2& a)
{
  return {y.x() + std::cos(y.y()) * a.x() + std::sin(y.y()) * a.y(), y.y()};
}

/// The state entries of the wall `line` written about the anchor `a` (unanchored's inverse).
Vector2 anchoredAt(const Vector2& line, const Vector2& a) { return unanchored(line, -a); }

/// d unanchored(y, a) / dy at direction alpha: rho gains n'(alpha) . a per radian.
Matrix2 anchorJacobianAt(double alpha, const Vector2& a)
{
  Matrix2 J = Matrix2::Identity();
  J(0, 1) = -std::sin(alpha) * a.x() + std::cos(alpha) * a.y();
  return J;
}

/// A wall `line` of the filter frame with covariance `covariance` as the state holds it,
/// written about `anchor`: the mean and the covariance carried by the change of chart.
std::pair<Vector2, Matrix2> wallIntoState(const Vector2& line, const Matrix2& covariance, const Vector2& anchor)
{
  const Vector2 y = anchoredAt(line, anchor);
  const Matrix2 toState = anchorJacobianAt(y.y(), -anchor);
  return {y, toState * covariance * toState.transpose()};
}

/// A feature covariance must be a finite symmetric positive definite 2x2 matrix.
void requireCovariance(const Eigen::Matrix2d& c, const std::string& what)
{
  if (!c.allFinite() || std::abs(c(0, 1) - c(1, 0)) > 1e-9 * (std::abs(c(0, 0)) + std::abs(c(1, 1))) ||
      c(0, 0) <= 0 || c.determinant() <= 0)
    throw std::invalid_argument(what + ": the covariance is not a finite symmetric positive definite matrix");
}
}  // namespace

EkfSlamFilter::EkfSlamFilter(const SlamOptions& options, const OdometryNoiseModel& odometryNoise)
    : options_(options),
      odometryNoise_(odometryNoise),
      tentative_(TentativeGates(options)),
      guard_(options.symmetryTolerance, options.fullHealthCheckEverySteps, kVehicleSize)
{
  KF_options.method = options.updateMethod == UpdateMethod::Joint ? mrpt::bayes::kfEKFNaive
                                                      : mrpt::bayes::kfEKFAlaDavison;
  KF_options.use_analytic_observation_jacobian = true;
  KF_options.use_analytic_transition_jacobian = true;
  start(Pose2(0, 0, 0));
}

void EkfSlamFilter::start(const Pose2& pose)
{
  m_xkk.resize(kVehicleSize);
  origin_ = Vector2(pose.x, pose.y);
  m_xkk[0] = 0.0;
  m_xkk[1] = 0.0;
  m_xkk[2] = wrapToPi(pose.phi);
  m_xkk[kTurnScaleError] = options_.initialTurnScale;  // 0: the odometry's turns taken as calibrated
  m_xkk[kRangeScaleError] = 0.0;  // the ranges likewise
  m_xkk[kHeadingDrift] = 0.0;     // and the wheels' radii
  m_pkk.setSize(kVehicleSize, kVehicleSize);
  m_pkk.setZero();
  const double sxy = options_.initialSigmaXyM, sth = degToRad(options_.initialSigmaThetaDeg);
  m_pkk(0, 0) = m_pkk(1, 1) = sxy * sxy;
  m_pkk(2, 2) = sth * sth;
  m_pkk(kTurnScaleError, kTurnScaleError) = options_.initialSigmaTurnScale * options_.initialSigmaTurnScale;
  m_pkk(kRangeScaleError, kRangeScaleError) = options_.initialSigmaRangeScale * options_.initialSigmaRangeScale;
  m_pkk(kHeadingDrift, kHeadingDrift) = options_.initialSigmaHeadingDrift * options_.initialSigmaHeadingDrift;
  landmarks_.clear();
  nextId_ = 0;
  tentative_ = TentativeLandmarks(TentativeGates(options_));
  stepsProcessed_ = 0;
  localMatches_ = 0;
  lostWallGrowths_ = 0;
  guard_.reset();
  travel_ = 0;
  predictedRobot_ = robotState();
  frozen_ = false;
  frozenMap_.clear();
  frozenGiven_.clear();
}

void EkfSlamFilter::addMap(const std::vector<results::Landmark>& map, bool frozen)
{
  for (std::size_t k = 0; k < map.size(); ++k)
  {
    const std::string what = "map landmark " + std::to_string(k);
    if (!map[k].params.allFinite()) throw std::invalid_argument(what + ": the parameters are not finite");
    requireCovariance(map[k].covariance, what);
  }
  const std::size_t first = landmarks_.size();
  const std::size_t n = landmarkOffset(first + map.size());
  const Eigen::VectorXd x = m_xkk.asEigen();
  const Eigen::MatrixXd P = m_pkk.asEigen();
  m_xkk.resize(n);
  m_xkk.asEigen().head(x.size()) = x;
  m_pkk.setSize(n, n);
  m_pkk.setZero();
  m_pkk.asEigen().topLeftCorner(P.rows(), P.cols()) = P;
  for (std::size_t k = 0; k < map.size(); ++k)
  {
    const std::size_t offset = landmarkOffset(first + k);
    const results::Landmark l = shifted(map[k], false);  // into the filter's frame
    const bool isLine = l.type == results::LandmarkType::Line;
    LandmarkInfo info;
    info.type = l.type;
    if (l.extent)
      info.extent = Segment{Eigen::Vector2d((*l.extent)[0].x, (*l.extent)[0].y),
                            Eigen::Vector2d((*l.extent)[1].x, (*l.extent)[1].y)};
    // A saved wall is written about the middle of its seen extent, where it was heard.
    if (isLine && l.extent && options_.wallAnchor == WallAnchor::FirstSighting)
      info.anchor = 0.5 * (info.extent.a + info.extent.b);
    Vector2 y = l.params;
    Matrix2 covariance = 0.5 * (l.covariance + l.covariance.transpose());
    if (isLine)
      std::tie(y, covariance) = wallIntoState(Vector2(l.params.x(), wrapToPi(l.params.y())), covariance, info.anchor);
    m_xkk[offset] = y.x();
    m_xkk[offset + 1] = y.y();
    m_pkk.asEigen().block<2, 2>(offset, offset) = covariance;
    info.observations = l.observations;
    if (l.type == results::LandmarkType::Line && l.facing)
      info.facing = Vector2(l.facing->x, l.facing->y);  // only its side is used
    info.firstEstimate = y;
    // A saved radius is a fitted one: used as it is (no sightings of this run yet to refit).
    if (l.type == results::LandmarkType::Point && cylinders())
    {
      info.radius = l.radius;
      info.savedRadius = true;
    }
    info.id = nextId_++;
    // No sighting in this run yet: a saved map's duplicates merge as the run's own would.
    landmarks_.push_back(info);
  }
  frozen_ = frozen;
  frozenMap_ = frozen ? filterFrameLandmarks() : std::vector<results::Landmark>{};
  frozenGiven_.clear();
  if (frozen)
  {
    for (std::size_t j = 0; j < first; ++j) frozenGiven_.push_back(shifted(frozenMap_[j], true));
    frozenGiven_.insert(frozenGiven_.end(), map.begin(), map.end());
  }
}

// ---------------------------------------------------------------------------------------------
// Cylinder landmarks (point_model = cylinder).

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

void EkfSlamFilter::restoreFrozenMap()
{
  const auto n = Eigen::Index(m_xkk.size());
  const auto v = Eigen::Index(kVehicleSize);
  auto P = m_pkk.asEigen();
  P.block(0, v, v, n - v).setZero();
  P.block(v, 0, n - v, v).setZero();
  P.block(v, v, n - v, n - v).setZero();
  for (std::size_t j = 0; j < frozenMap_.size(); ++j)
  {
    const auto offset = Eigen::Index(landmarkOffset(j));
    Vector2 y = frozenMap_[j].params;
    Matrix2 covariance = frozenMap_[j].covariance;
    if (frozenMap_[j].type == results::LandmarkType::Line)
      std::tie(y, covariance) = wallIntoState(y, covariance, landmarks_[j].anchor);
    m_xkk[offset] = y.x();
    m_xkk[offset + 1] = y.y();
    P.block<2, 2>(offset, offset) = covariance;
  }
}

Eigen::Vector3d EkfSlamFilter::robotState() const { return {m_xkk[0], m_xkk[1], m_xkk[2]}; }

Vector2 EkfSlamFilter::anchoredState(std::size_t index) const
{
  const std::size_t offset = landmarkOffset(index);
  return {m_xkk[offset], m_xkk[offset + 1]};
}

Vector2 EkfSlamFilter::landmarkState(std::size_t index) const
{
  const Vector2 y = anchoredState(index);
  return landmarks_[index].type == results::LandmarkType::Line ? unanchored(y, landmarks_[index].anchor) : y;
}

Matrix2 EkfSlamFilter::anchorJacobian(std::size_t index, double alpha) const
{
  return landmarks_[index].type == results::LandmarkType::Line ? anchorJacobianAt(alpha, landmarks_[index].anchor)
                                                               : Matrix2(Matrix2::Identity());
}

Vector2 EkfSlamFilter::newWallAnchor() const
{
  return options_.wallAnchor == WallAnchor::FirstSighting ? Vector2(robotState().head<2>()) : Vector2::Zero();
}

double EkfSlamFilter::turnScaleError() const { return m_xkk[kTurnScaleError]; }

double EkfSlamFilter::turnScaleErrorSigma() const
{
  return std::sqrt(m_pkk(kTurnScaleError, kTurnScaleError));
}

double EkfSlamFilter::headingDrift() const { return m_xkk[kHeadingDrift]; }

double EkfSlamFilter::headingDriftSigma() const
{
  return std::sqrt(m_pkk(kHeadingDrift, kHeadingDrift));
}

double EkfSlamFilter::rangeScaleError() const { return m_xkk[kRangeScaleError]; }

double EkfSlamFilter::rangeScaleErrorSigma() const
{
  return std::sqrt(m_pkk(kRangeScaleError, kRangeScaleError));
}

Pose2 EkfSlamFilter::robotPose() const { return Pose2(m_xkk[0] + origin_.x(), m_xkk[1] + origin_.y(), m_xkk[2]); }

Eigen::Matrix3d EkfSlamFilter::robotCovariance() const
{
  return m_pkk.asEigen().block<3, 3>(0, 0);
}

Eigen::VectorXd EkfSlamFilter::stateVector() const { return m_xkk.asEigen(); }

StateCovarianceRef EkfSlamFilter::stateCovariance() const { return m_pkk.asEigen(); }

std::vector<results::Landmark> EkfSlamFilter::landmarks() const
{
  std::vector<results::Landmark> out = filterFrameLandmarks();
  for (results::Landmark& l : out) l = shifted(std::move(l), true);
  // A frozen map is as it was given (restoreFrozenMap holds the state to it).
  if (frozen_)
    for (std::size_t j = 0; j < std::min(out.size(), frozenGiven_.size()); ++j)
    {
      out[j].params = frozenGiven_[j].params;
      out[j].covariance = frozenGiven_[j].covariance;
    }
  return out;
}

results::Landmark EkfSlamFilter::shifted(results::Landmark l, bool toWorld) const
{
  const Vector2 o = toWorld ? origin_ : Vector2(-origin_);
  if (l.type == results::LandmarkType::Point)
    l.params += o;
  else
  {
    // n(alpha) . x = rho in one frame is n . (x - o) = rho - n . o in the other: rho moves by
    // n . o, and d rho / d alpha = n'(alpha) . o carries the covariance along.
    const double alpha = l.params.y();
    const Vector2 n(std::cos(alpha), std::sin(alpha)), dn(-std::sin(alpha), std::cos(alpha));
    l.params.x() += n.dot(o);
    Matrix2 J = Matrix2::Identity();
    J(0, 1) = dn.dot(o);
    l.covariance = J * l.covariance * J.transpose();
  }
  if (l.extent)
    for (Point2& end : *l.extent) end = Point2(end.x + o.x(), end.y + o.y());
  return l;
}

std::vector<results::Landmark> EkfSlamFilter::filterFrameLandmarks() const
{
  std::vector<results::Landmark> out;
  for (std::size_t i = 0; i < landmarks_.size(); ++i)
  {
    results::Landmark r;
    r.id = landmarks_[i].id;
    r.type = landmarks_[i].type;
    r.params = landmarkState(i);
    const Matrix2 J = anchorJacobian(i, r.params.y());
    r.covariance = J * m_pkk.asEigen().block<2, 2>(landmarkOffset(i), landmarkOffset(i)) * J.transpose();
    if (r.type == results::LandmarkType::Line)
    {
      const Segment seen = projectedOntoLine(landmarks_[i].extent, r.params);
      r.extent = std::array<Point2, 2>{Point2(seen.a.x(), seen.a.y()), Point2(seen.b.x(), seen.b.y())};
    }
    r.observations = landmarks_[i].observations;
    if (r.type == results::LandmarkType::Point) r.radius = landmarks_[i].radius;
    if (r.type == results::LandmarkType::Line && !landmarks_[i].facing.isZero())
      r.facing = Point2(landmarks_[i].facing.x(), landmarks_[i].facing.y());
    out.push_back(r);
  }
  return out;
}

Eigen::Matrix<double, 5, 3> EkfSlamFilter::unobservableDirections(std::size_t index) const
{
  // Columns: the whole map (robot and landmarks) moved by 1 m in x, in y, turned by 1 rad about
  // the origin. A point p turns by J p (J the 90-degree rotation); a line (rho, alpha) moves
  // its rho by n(alpha) . t for a translation t and turns its alpha.
  Eigen::Matrix<double, 5, 3> N = Eigen::Matrix<double, 5, 3>::Zero();
  N(0, 0) = N(1, 1) = N(2, 2) = 1.0;
  N(0, 2) = -predictedRobot_.y();
  N(1, 2) = predictedRobot_.x();
  const LandmarkInfo& info = landmarks_.at(index);
  // At the first estimate, constant over the run as the landmark's block of N must be for
  // N_{k+1} = F_k N_k (the landmark does not move): anchored at the current estimate for a
  // landmark's first 10 or 30 updates instead, pioneer_office's NEES median went 3.3 -> 8-9.
  const Vector2& first = info.firstEstimate;
  if (info.type == results::LandmarkType::Line)
  {
    // Written about the anchor a, rho - n(alpha) . a loses n'(alpha) . a per radian of turn.
    N(3, 0) = std::cos(first.y());
    N(3, 1) = std::sin(first.y());
    N(3, 2) = std::sin(first.y()) * info.anchor.x() - std::cos(first.y()) * info.anchor.y();
    N(4, 2) = 1.0;
  }
  else
  {
    N(3, 0) = N(4, 1) = 1.0;
    N(3, 2) = -first.y();
    N(4, 2) = first.x();
  }
  return N;
}

namespace
{
/// H* = H - H N (N^T N)^-1 N^T: the nearest H (Frobenius) with H* N = 0 (Huang et al. 2010),
/// H = [byRobot byLandmark], one row per measurement component.
template <int Rows>
void projectOutOf(const Eigen::Matrix<double, 5, 3>& N, Eigen::Matrix<double, Rows, 3>& byRobot,
                  Eigen::Matrix<double, Rows, 2>& byLandmark)
{
  Eigen::Matrix<double, Rows, 5> H;
  H << byRobot, byLandmark;
  H -= (H * N) * (N.transpose() * N).ldlt().solve(N.transpose());
  byRobot = H.template leftCols<3>();
  byLandmark = H.template rightCols<2>();
}
}  // namespace

void EkfSlamFilter::constrainToObservable(std::size_t index, Matrix2x3& byRobot, Matrix2& byLandmark) const
{
  projectOutOf<2>(unobservableDirections(index), byRobot, byLandmark);
}

void EkfSlamFilter::constrainToObservable(std::size_t index, Eigen::RowVector3d& byRobot,
                                          Eigen::RowVector2d& byLandmark) const
{
  projectOutOf<1>(unobservableDirections(index), byRobot, byLandmark);
}

PredictedMeasurement EkfSlamFilter::predictRaw(std::size_t index) const
{
  const LandmarkInfo& info = landmarks_.at(index);
  const bool isPoint = info.type == results::LandmarkType::Point;
  const Eigen::Vector3d robot = robotState();
  const Vector2 landmark = landmarkState(index);
  if (options_.jacobians == JacobianPoint::ObservabilityConstrained)
  {
    PredictedMeasurement p = isPoint && info.radius > 0
                                 ? predictCylinderPoint(robot, landmark, info.radius, cylinderViewOffset())
                                 : (isPoint ? predictPoint(robot, landmark) : predictLine(robot, landmark));
    if (!isPoint) p.dhByLandmark *= anchorJacobian(index, landmark.y());  // by the state's entries
    constrainToObservable(index, p.dhByRobot, p.dhByLandmark);
    return p;
  }
  if (isPoint && info.radius > 0)  // a cylinder (point_model = cylinder, its radius fitted)
    return options_.jacobians == JacobianPoint::Current
               ? predictCylinderPoint(robot, landmark, info.radius, cylinderViewOffset())
               : predictCylinderPointLinearisedAt(robot, landmark, info.radius, cylinderViewOffset(), robot,
                                                  info.firstEstimate);
  if (isPoint)
    return options_.jacobians == JacobianPoint::Current
               ? predictPoint(robot, landmark)
               : predictPointLinearisedAt(robot, landmark, robot, info.firstEstimate);
  if (options_.jacobians == JacobianPoint::Current)
  {
    PredictedMeasurement p = predictLine(robot, landmark);
    p.dhByLandmark *= anchorJacobian(index, landmark.y());
    return p;
  }
  // First-estimates Jacobians: the landmark at its first estimate; the robot at its current
  // estimate, which is its first (the prediction x_{k|k-1}) whenever the filter linearises: the
  // association and the base class's Jacobians both come before this step's update.
  const Vector2 first = unanchored(info.firstEstimate, info.anchor);
  PredictedMeasurement p = predictLineLinearisedAt(robot, landmark, robot, first);
  p.dhByLandmark *= anchorJacobian(index, first.y());
  return p;
}

PredictedMeasurement EkfSlamFilter::predictLandmark(std::size_t index) const
{
  return predictRaw(index);
}

Segment EkfSlamFilter::toWorld(const Segment& s) const
{
  const Eigen::Vector3d r = robotState();
  const Eigen::Rotation2Dd rotation(r.z());
  return {r.head<2>() + rotation * s.a, r.head<2>() + rotation * s.b};
}

// ---------------------------------------------------------------------------------------------
// One step.

std::vector<Measurement> EkfSlamFilter::measurementsOf(const detect::StepFeatures& f,
                                                       std::vector<Segment>& segments) const
{
  std::vector<Measurement> out;
  const std::string where = "step " + std::to_string(f.step);
  if (options_.usePoints)
    for (std::size_t i = 0; i < f.points.size(); ++i)
    {
      const auto& p = f.points[i];
      const std::string what = where + " point feature " + std::to_string(i);
      if (!std::isfinite(p.position.x) || !std::isfinite(p.position.y))
        throw std::invalid_argument(what + ": the position is not finite");
      requireCovariance(p.covariance, what);
      out.push_back({results::LandmarkType::Point, toVector(p.position), options_.pointCovarianceScale * p.covariance});
      segments.emplace_back();
    }
  if (options_.useLines)
    for (std::size_t i = 0; i < f.lines.size(); ++i)
    {
      const auto& l = f.lines[i];
      const std::string what = where + " line feature " + std::to_string(i);
      if (!std::isfinite(l.rho) || !std::isfinite(l.alpha) || l.rho < 0)
        throw std::invalid_argument(what + ": (rho, alpha) must be finite with rho >= 0");
      requireCovariance(l.covariance, what);
      out.push_back({results::LandmarkType::Line, Vector2(l.rho, wrapToPi(l.alpha)),
                     options_.lineCovarianceScale * l.covariance,
                     std::max(1, int(l.readings / 3))});
      segments.push_back({toVector(l.endpointA), toVector(l.endpointB)});
    }
  return out;
}

bool EkfSlamFilter::sightedBy(const TentativeLandmark& candidate, const std::vector<Measurement>& measurements,
                              const std::vector<Segment>& segments, std::size_t count) const
{
  const Eigen::Vector3d robot = robotState();
  for (std::size_t i = 0; i < std::min(count, measurements.size()); ++i)
  {
    const Measurement& m = measurements[i];
    if (m.type != candidate.type) continue;
    const bool isPoint = m.type == results::LandmarkType::Point;
    const InitialisedLandmark world = isPoint ? pointFromMeasurement(robot, m.z) : lineFromMeasurement(robot, m.z);
    if (tentative_.matches(candidate, m.type, world.y, isPoint ? Segment{} : toWorld(segments[i]))) return true;
  }
  return false;
}

StepReport EkfSlamFilter::processStep(const detect::StepFeatures& features,
                                      const Eigen::Vector3d& increment)
{
  step_ = features.step;
  time_ = features.time;
  tentative_.advance(features.freshEchoShare);  // the auto confirmations and age
  StepReport report;

  phase_ = Phase::Predict;
  increment_ = increment;
  travel_ += std::hypot(increment.x(), increment.y());
  runOneKalmanIteration();
  checkHealth(false);
  predictedRobot_ = robotState();

  std::vector<Segment> segments;
  std::vector<Measurement> measurements = measurementsOf(features, segments);
  for (const auto& m : measurements)
    (m.type == results::LandmarkType::Point ? report.pointsOffered : report.linesOffered)++;

  std::vector<LandmarkPrediction> predictions;
  predictions.reserve(landmarks_.size());
  for (std::size_t j = 0; j < landmarks_.size(); ++j)
    predictions.push_back({j, landmarks_[j].type, landmarkOffset(j), predictRaw(j), radiusCovariance(j)});
  const JcbbGates gates{options_.individualChi2Probability, options_.jointChi2Probability, 0};
  const std::size_t stepMeasurements = measurements.size();
  std::optional<AssociationProblem> stepProblem(std::in_place, measurements, std::move(predictions),
                                                m_pkk.asEigen());
  forbidDistantWallPieces(*stepProblem, segments);
  JcbbResult stepResult = jointCompatibilityBranchAndBound(*stepProblem, gates);

  // The local-map match: the step's measurements and the recent tentative candidates against
  // the local group of mapped landmarks, gated with the robot's covariance widened by the
  // unmodelled drift (see SlamOptions::localMatch).
  std::optional<AssociationProblem> localProblem;
  JcbbResult localResult;
  std::vector<std::size_t> localCandidates;  ///< tentative index of measurement stepMeasurements + k
  bool localAccepted = false;
  const LocalMatchTrigger trigger =
      !frozen_ && options_.localMatch ? localMatchWanted(*stepProblem, stepResult) : LocalMatchTrigger::None;
  if (trigger != LocalMatchTrigger::None)
  {
    std::vector<Measurement> local(measurements.begin(),
                                   measurements.begin() +
                                       long(std::min(stepMeasurements, std::size_t(options_.localMatchMaxMeasurements))));
    std::vector<Segment> localSegments(segments.begin(), segments.begin() + long(local.size()));
    const auto& candidates = tentative_.candidates();
    const Eigen::Vector3d r = robotState();
    const Eigen::Rotation2Dd toRobot(-r.z());
    for (std::size_t k = candidates.size(); k-- > 0 && local.size() < std::size_t(options_.localMatchMaxMeasurements);)
    {
      const TentativeLandmark& c = candidates[k];
      if (c.lastSeenStep == step_) continue;  // this step's own sighting is already a measurement
      // So is a candidate that one of the step's own measurements sights again (it would
      // confirm it): the two are one object, and offered twice they could pair with two
      // neighbours of a lattice (table legs 0.7 m apart) shifted together, a pairing the joint
      // test cannot refuse.
      if (sightedBy(c, measurements, segments, stepMeasurements)) continue;
      const bool isPoint = c.type == results::LandmarkType::Point;
      const Vector2 z = isPoint ? predictPoint(r, c.params).h : predictLine(r, c.params).h;
      local.push_back({c.type, z, c.measurementCovariance, 1});
      localSegments.push_back(isPoint ? Segment{}
                                      : Segment{toRobot * (c.extent.a - r.head<2>()),
                                                toRobot * (c.extent.b - r.head<2>())});
      localCandidates.push_back(k);
    }
    std::vector<LandmarkPrediction> group;
    for (std::size_t j : localGroup())
      group.push_back({j, landmarks_[j].type, landmarkOffset(j), predictRaw(j), radiusCovariance(j)});
    StateCovariance widened = m_pkk.asEigen();
    const double sxy = options_.localMatchSigmaXyM, sth = degToRad(options_.localMatchSigmaThetaDeg);
    widened(0, 0) += sxy * sxy;
    widened(1, 1) += sxy * sxy;
    widened(2, 2) += sth * sth;
    AssociationProblem gating(local, group, widened);
    forbidDistantWallPieces(gating, localSegments);
    JcbbGates localGates = gates;
    localGates.maxNodes = std::size_t(options_.localMatchMaxNodes);
    localResult = jointCompatibilityBranchAndBound(gating, localGates);
    // Accepted only when it recognises more than the step's own association did and, with
    // fewer than local_match_unambiguous_pairings pairings (too few for the joint test to
    // tell a lattice of similar landmarks apart), when each paired measurement has a single
    // individually compatible landmark in the group.
    bool unambiguous = localResult.pairings >= std::size_t(options_.localMatchUnambiguousPairings);
    if (!unambiguous)
    {
      unambiguous = true;
      const double gate = chiSquareQuantile(options_.individualChi2Probability, 2);
      for (std::size_t i = 0; i < localResult.pairing.size() && unambiguous; ++i)
      {
        if (!localResult.pairing[i]) continue;
        std::size_t compatible = 0;
        for (std::size_t j = 0; j < group.size(); ++j)
          compatible += gating.allowed(i, j) && gating.individualDistance(i, j) < gate;
        unambiguous = compatible == 1;
      }
    }
    // Tried for a return, the widened gate stands for the drift since a landmark was last
    // seen: a match must recognise such a landmark. A sighting of a landmark seen lately that
    // the step's gate refused is off, not drifted (office seed 3, step 801: a sighting of the
    // column, 12 cm from its prediction, forced in alone, took the robot's error from 11 to
    // 29 mm over the next steps).
    const bool returnSeen = trigger != LocalMatchTrigger::Return || !options_.localMatchRequiresReturn ||
                            recognisesReturn(stepResult, localResult, group);
    if (unambiguous && returnSeen && localResult.pairings >= std::size_t(options_.localMatchMinPairings) &&
        localResult.pairings > stepResult.pairings)
    {
      localAccepted = true;
      localProblem.emplace(local, group, m_pkk.asEigen());
      forbidDistantWallPieces(*localProblem, localSegments);
      segments = localSegments;
      ++localMatches_;
    }
  }
  const AssociationProblem& problem = localAccepted ? *localProblem : *stepProblem;
  const JcbbResult& result = localAccepted ? localResult : stepResult;

  updates_.clear();
  recordedOnly_.clear();
  matchedWalls_.clear();
  updateOfLandmark_.clear();
  updatePairs_.clear();
  newLandmarks_.clear();
  newLandmarkRecords_.clear();
  nextNewLandmark_ = 0;
  chooseUpdates(problem, result, report, localAccepted);
  if (!localAccepted && !frozen_) growCovarianceForLostWalls();
  markSeen(problem, result);
  if (localAccepted)
  {
    // The candidates recognised as mapped landmarks leave the tentative list (in descending
    // index order, so that the indices of the others stay valid).
    std::vector<std::size_t> recognised;
    const std::size_t firstCandidate = problem.measurements().size() - localCandidates.size();
    for (std::size_t k = 0; k < localCandidates.size(); ++k)
      if (result.pairing[firstCandidate + k]) recognised.push_back(localCandidates[k]);
    std::sort(recognised.rbegin(), recognised.rend());
    for (std::size_t k : recognised) tentative_.remove(k);
  }
  // A frozen map gains nothing; only the step's own measurements may start landmarks.
  const std::size_t ownMeasurements =
      localAccepted ? std::min(stepMeasurements, std::size_t(options_.localMatchMaxMeasurements))
                    : stepMeasurements;
  if (!frozen_) handleUnpaired(problem, result, segments, report, ownMeasurements);

  const std::size_t mappedBefore = landmarks_.size();
  const std::vector<bool> wallSensors = wallSensorsUsed(features, ownMeasurements);
  if (!updates_.empty() || !newLandmarks_.empty())
  {
    phase_ = Phase::Update;
    runOneKalmanIteration();
    if (frozen_) restoreFrozenMap();
  }
  finishStep(report);
  // The readings after the walls' update, against the landmarks mapped before this step
  // (a new one's TBF feature already used this step's readings).
  if (pointReadings() || lineReadings())
  {
    updateWithReadings(features, wallSensors, mappedBefore, report);
    if (frozen_) restoreFrozenMap();
  }
  if (!frozen_) growPairedLineExtents(problem, result, segments);
  // With point_updates = readings the sightings' fit is one of two the radius is chosen from
  // (chooseReadingsRadius).
  if (!frozen_ && cylinders()) updateRadii(problem, result, ownMeasurements);
  if (!frozen_) squareWalls(report);
  if (!frozen_) slabWalls(report);
  ++stepsProcessed_;
  if (!frozen_ && options_.mergeDuplicates &&
      stepsProcessed_ % std::size_t(options_.mergeCheckEverySteps) == 0)
    report.merges = mergeDuplicates(options_.mergeLineGapM);
  checkHealth(true);
  return report;
}

// ---------------------------------------------------------------------------------------------
// Landmarks updated with raw readings (point_updates = readings, line_updates = readings).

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

std::vector<double> EkfSlamFilter::lineDirections() const
{
  // Only the turn about the walls' middles needs them (jacobians = current).
  if (options_.jacobians != JacobianPoint::Current) return {};
  std::vector<double> alpha(landmarks_.size(), 0.0);
  for (std::size_t j = 0; j < landmarks_.size(); ++j)
    if (landmarks_[j].type == results::LandmarkType::Line) alpha[j] = m_xkk[landmarkOffset(j) + 1];
  return alpha;
}

// A wall's error is a turn about a point of the wall (its seen extent's middle A), not
// about the world origin. In (rho, alpha) the lines through A lie on the curve
// rho = A . n(alpha), so a Gaussian in (rho, alpha) knows the wall well near A only for the
// alpha it was computed at: when an update turns the estimate by d alpha, the point that
// (rho, alpha)'s covariance pins moves along the wall by about rho d alpha (1 degree of a
// wall 10 m from the origin: 17 cm), and readings taken at A then look like readings from
// that far away, a lever that tells alpha. From a turn in place the readings' only true
// lever is the ring's radius, so the walls became sure of a wrong direction and the robot
// heading followed (office seed 1: alpha 2.0 +- 0.48 degrees off where a least-squares fit
// of the same readings gives 0.8 +- 0.54). Kept in the chart (d, alpha) with
// rho = A . n(alpha) + d, an update is a turn about A: rho follows it exactly and the
// covariance is carried by the change of chart, a shear that adds A . (t(alpha1) -
// t(alpha0)) times alpha's row and column to rho's (t = dn / dalpha). The estimate and
// covariance then do not depend on where the world's origin is. Only with the current
// estimate's Jacobians: first estimates keep every wall's Jacobian at one alpha, so its
// readings' levers stay those of that linearisation and gain no such information (office
// seeds 1-10 with the transport under first estimates: NEES median 8.8 -> 39). Features
// (line_updates = features) keep the plain update. Nor with observability-constrained
// Jacobians, whose walls are tied to their first estimates in N: with the transport,
// pioneer_office seeds 1-20 (max_pairing_sigma_m = 0.2) went 0.132 -> 0.289 m, NEES median
// 3.3 -> 9.6.
void EkfSlamFilter::turnWallsAboutThemselves(const std::vector<double>& alphaBefore)
{
  if (options_.jacobians != JacobianPoint::Current) return;
  auto P = m_pkk.asEigen();
  for (std::size_t j = 0; j < landmarks_.size(); ++j)
  {
    if (landmarks_[j].type != results::LandmarkType::Line) continue;
    const auto o = Eigen::Index(landmarkOffset(j));
    const double a0 = alphaBefore[j], a1 = m_xkk[std::size_t(o + 1)];
    if (a1 == a0) continue;
    // The middle, from the anchor the state writes the wall about.
    const Vector2 A = 0.5 * (landmarks_[j].extent.a + landmarks_[j].extent.b) - landmarks_[j].anchor;
    const Vector2 n0(std::cos(a0), std::sin(a0)), n1(std::cos(a1), std::sin(a1));
    const Vector2 t0(-n0.y(), n0.x()), t1(-n1.y(), n1.x());
    // The linear update moved rho by dd + (A . t0) d alpha; the turn about A moves it by
    // dd + A . (n1 - n0).
    m_xkk[std::size_t(o)] += A.dot(n1 - n0) - A.dot(t0) * (a1 - a0);
    const double shear = A.dot(t1 - t0);
    P.row(o) += shear * P.row(o + 1);
    P.col(o) += shear * P.col(o + 1);
  }
}

void EkfSlamFilter::squareWalls(StepReport& report)
{
  // Walls meeting at right angles (SlamOptions::rightAngleSigmaDeg): the constraint
  // wrap(alpha_j - alpha_ref) to the nearest multiple of 90 degrees = 0, a scalar measurement
  // of the two walls' directions only (H = +1 at alpha_j, -1 at alpha_ref), applied once per
  // wall. It involves no robot state, so it says nothing about the unobservable global
  // rotation and keeps any Jacobian scheme's consistency.
  if (!(options_.rightAngleSigmaDeg > 0)) return;
  const double minLength = options_.rightAngleMinLengthM;
  const auto length = [&](std::size_t j) { return (landmarks_[j].extent.b - landmarks_[j].extent.a).norm(); };
  std::optional<std::size_t> reference;
  for (std::size_t j = 0; j < landmarks_.size(); ++j)
    if (landmarks_[j].type == results::LandmarkType::Line && (landmarks_[j].squared || length(j) >= minLength))
    {
      reference = j;
      break;
    }
  if (!reference) return;
  landmarks_[*reference].squared = true;
  const double quarter = 0.5 * kPi, sigma = degToRad(options_.rightAngleSigmaDeg),
               tolerance = degToRad(options_.rightAngleToleranceDeg);
  auto P = m_pkk.asEigen();
  const auto r = Eigen::Index(landmarkOffset(*reference) + 1);
  for (std::size_t j = 0; j < landmarks_.size(); ++j)
  {
    if (landmarks_[j].type != results::LandmarkType::Line || landmarks_[j].squared || length(j) < minLength) continue;
    const auto i = Eigen::Index(landmarkOffset(j) + 1);
    const double d = m_xkk[std::size_t(i)] - m_xkk[std::size_t(r)];
    const double off = d - quarter * std::round(d / quarter);  // h: how far from square
    if (std::abs(off) > tolerance) continue;
    const Eigen::VectorXd a = P.col(i) - P.col(r);
    if (!wallPriorUpdate(a, a[i] - a[r] + sigma * sigma, -off, options_.rightAngleChi2Probability)) continue;
    landmarks_[j].squared = true;
    ++report.rightAngles;
  }
}

bool EkfSlamFilter::wallPriorUpdate(const Eigen::VectorXd& a, double S, double nu, double gateProbability)
{
  if (!(S > 0) || (gateProbability < 1 && nu * nu / S > chiSquareQuantile(gateProbability, 1))) return false;
  auto P = m_pkk.asEigen();
  const std::vector<double> alphaBefore = lineDirections();
  for (Eigen::Index i = 0; i < a.size(); ++i) m_xkk[std::size_t(i)] += a[i] * (nu / S);
  const Eigen::VectorXd c = a / std::sqrt(S);
  P.noalias() -= c * c.transpose();
  turnWallsAboutThemselves(alphaBefore);
  OnNormalizeStateVector();
  P.triangularView<Eigen::StrictlyLower>() = P.transpose();
  return true;
}

double EkfSlamFilter::slabThickness(const Vector2& lineJ, const Vector2& middleJ, const Vector2& lineK,
                                    const Vector2& facingK) const
{
  const Vector2 nJ(std::cos(lineJ.y()), std::sin(lineJ.y())), nK(std::cos(lineK.y()), std::sin(lineK.y()));
  const Vector2 p = middleJ - (middleJ.dot(nJ) - lineJ.x()) * nJ;  // on wall j
  return -(p.dot(nK) - lineK.x()) * (nK.dot(facingK) >= 0 ? 1.0 : -1.0);
}

void EkfSlamFilter::slabWalls(StepReport& report)
{
  // A slab's two faces (SlamOptions::slabMaxThicknessM), two scalar measurements of the two
  // walls' parameters only, applied once per pair of faces: the faces are parallel,
  // wrap(alpha_j - alpha_k) to the nearest multiple of 180 degrees = 0 (sigma
  // right_angle_sigma_deg, unless the right-angle prior already tied both), and wall j lies
  // slab_thickness_m behind wall k, its thickness t(rho_j, alpha_j, rho_k, alpha_k) measured at
  // the middle of j's seen extent (the Jacobian by central differences).
  if (!(options_.slabMaxThicknessM > 0)) return;
  const double minLength = options_.rightAngleMinLengthM;
  const double tolerance = degToRad(options_.rightAngleToleranceDeg);
  const auto length = [&](std::size_t j) { return (landmarks_[j].extent.b - landmarks_[j].extent.a).norm(); };
  auto P = m_pkk.asEigen();
  const auto alphaIndex = [](std::size_t j) { return Eigen::Index(landmarkOffset(j) + 1); };
  // The lines' angle apart from parallel, and its variance.
  const auto parallelOff = [&](std::size_t j, std::size_t k) {
    const double d = angleDifference(m_xkk[std::size_t(alphaIndex(j))], m_xkk[std::size_t(alphaIndex(k))]);
    return d - kPi * std::round(d / kPi);
  };
  const auto parallelVariance = [&](std::size_t j, std::size_t k) {
    const Eigen::Index aj = alphaIndex(j), ak = alphaIndex(k);
    return P(aj, aj) + P(ak, ak) - 2 * P(aj, ak);
  };
  // The thickness of j behind k, its Jacobian's product a = P H^T and H P H^T.
  struct Thickness
  {
    double value = 0, S = 0;
    Eigen::VectorXd a;
  };
  const auto thicknessOf = [&](std::size_t j, std::size_t k) {
    const Vector2 middle = 0.5 * (landmarks_[j].extent.a + landmarks_[j].extent.b);
    const Vector2 facingK = landmarks_[k].facing;
    const auto oj = Eigen::Index(landmarkOffset(j)), ok = Eigen::Index(landmarkOffset(k));
    const Eigen::Index index[4] = {oj, oj + 1, ok, ok + 1};
    const Vector2 &anchorJ = landmarks_[j].anchor, &anchorK = landmarks_[k].anchor;
    const auto t = [&](const Eigen::Vector4d& x) {
      return slabThickness(unanchored(x.head<2>(), anchorJ), middle, unanchored(x.tail<2>(), anchorK), facingK);
    };
    Eigen::Vector4d x;
    for (int i = 0; i < 4; ++i) x[i] = m_xkk[std::size_t(index[i])];
    Thickness result;
    result.value = t(x);
    result.a = Eigen::VectorXd::Zero(P.rows());
    Eigen::Vector4d H;
    for (int i = 0; i < 4; ++i)
    {
      const double step = 1e-6;
      Eigen::Vector4d up = x, down = x;
      up[i] += step;
      down[i] -= step;
      H[i] = (t(up) - t(down)) / (2 * step);
      result.a += P.col(index[i]) * H[i];
    }
    for (int i = 0; i < 4; ++i) result.S += H[i] * result.a[index[i]];
    return result;
  };
  for (std::size_t j = 0; j < landmarks_.size(); ++j)
  {
    const LandmarkInfo& wj = landmarks_[j];
    if (wj.type != results::LandmarkType::Line || wj.slabbed || wj.facing.isZero() || length(j) < minLength)
      continue;
    // The nearest face behind j: facing the other way, overlapping it along the line, within
    // the tolerance of parallel, j behind it by at most slab_max_thickness_m, each give or
    // take 3 sigma of the walls' estimates.
    std::optional<std::size_t> partner;
    double nearest = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < landmarks_.size(); ++k)
    {
      const LandmarkInfo& wk = landmarks_[k];
      if (k == j || wk.type != results::LandmarkType::Line || wk.slabbed || wk.facing.isZero() ||
          !(wj.facing.dot(wk.facing) < 0) || gapAlongLine(wk.extent, wj.extent, landmarkState(k)) > 0 ||
          std::abs(parallelOff(j, k)) > tolerance + 3.0 * std::sqrt(std::max(parallelVariance(j, k), 0.0)))
        continue;
      const Thickness t = thicknessOf(j, k);
      const double spread = 3.0 * std::sqrt(std::max(t.S, 0.0));
      if (t.value > -spread && t.value <= options_.slabMaxThicknessM + spread && t.value < nearest)
      {
        nearest = t.value;
        partner = k;
      }
    }
    if (!partner) continue;
    const std::size_t k = *partner;
    if (options_.rightAngleSigmaDeg > 0 && !(landmarks_[j].squared && landmarks_[k].squared))
    {
      Eigen::VectorXd a = P.col(alphaIndex(j)) - P.col(alphaIndex(k));
      const double sigma = degToRad(options_.rightAngleSigmaDeg);
      wallPriorUpdate(a, parallelVariance(j, k) + sigma * sigma, -parallelOff(j, k), options_.rightAngleChi2Probability);
    }
    const Thickness t = thicknessOf(j, k);
    const double sigma = options_.slabThicknessStdM;
    if (!wallPriorUpdate(t.a, t.S + sigma * sigma, options_.slabThicknessM - t.value, 0.99)) continue;
    landmarks_[j].slabbed = landmarks_[k].slabbed = true;
    ++report.slabs;
  }
}

void EkfSlamFilter::forbidDistantWallPieces(AssociationProblem& problem,
                                            const std::vector<Segment>& segments) const
{
  // An observed wall pairs only with map lines whose seen extent it overlaps or nearly touches,
  // so that collinear walls of one room (and parallel ones) are not confused.
  for (std::size_t i = 0; i < problem.measurements().size(); ++i)
  {
    if (problem.measurements()[i].type != results::LandmarkType::Line) continue;
    const Segment observed = toWorld(segments[i]);
    for (std::size_t k = 0; k < problem.predictions().size(); ++k)
    {
      const std::size_t j = problem.predictions()[k].landmark;
      // Nor with a face seen from its other side (a robot sees a wall from its own side).
      if (landmarks_[j].type == results::LandmarkType::Line &&
          (gapAlongLine(landmarks_[j].extent, observed, landmarkState(j)) > options_.lineExtentGapM ||
           !onSeenSide(j, robotState().head<2>())))
        problem.forbid(i, k);
    }
  }
}

double EkfSlamFilter::matchWidening(std::size_t landmark, const PredictedRange& h) const
{
  return matchWidening(landmark, h, landmark, h);
}

double EkfSlamFilter::matchWidening(std::size_t a, const PredictedRange& ha, std::size_t b,
                                    const PredictedRange& hb) const
{
  const auto matched = [&](std::size_t j) {
    return std::find(matchedWalls_.begin(), matchedWalls_.end(), j) != matchedWalls_.end();
  };
  if (matchedWalls_.empty() || !matched(a) || !matched(b)) return 0.0;
  // The widening the match was accepted under (processStep): sxy^2 on x and y, sth^2 on theta.
  const double sxy = options_.localMatchSigmaXyM, sth = degToRad(options_.localMatchSigmaThetaDeg);
  return (ha.dhByRobot[0] * hb.dhByRobot[0] + ha.dhByRobot[1] * hb.dhByRobot[1]) * sxy * sxy +
         ha.dhByRobot[2] * hb.dhByRobot[2] * sth * sth;
}

void EkfSlamFilter::chooseUpdates(const AssociationProblem& problem, const JcbbResult& result,
                                  StepReport& report, bool everyPairing)
{
  // The paper updates with at most one point and one line per step. Take the most informative
  // paired measurements per type: the smallest innovation covariance (determinant). Ranking
  // by the innovation itself (the smallest Mahalanobis distance) would be a selection bias:
  // the filter would keep the sightings that agree with it best, shrink its covariance as if
  // it had been corrected, and become overconfident.
  std::vector<std::pair<double, std::size_t>> ranked;
  for (std::size_t i = 0; i < result.pairing.size(); ++i)
    if (result.pairing[i])
    {
      ranked.emplace_back(problem.innovationCovariance(i, *result.pairing[i]).determinant(), i);
      (problem.measurements()[i].type == results::LandmarkType::Point ? report.pointsPaired
                                                             : report.linesPaired)++;
    }
  std::sort(ranked.begin(), ranked.end());
  std::size_t points = 0, lines = 0;
  for (const auto& [uncertainty, i] : ranked)
  {
    (void)uncertainty;
    const Measurement& m = problem.measurements()[i];
    const bool isPoint = m.type == results::LandmarkType::Point;
    const std::size_t j = *result.pairing[i];
    // point_update_travel_m: a point sighting before the robot has travelled that far since
    // its landmark's last update is recorded for the smoother only (weighed as
    // point_correlation_travel_m says), outside the per-step limit, which counts the filter's
    // updates; an update after it is one independent measurement at its own covariance.
    const bool spaced = isPoint && options_.pointUpdateTravelM > 0;
    const auto& lastTravel = landmarks_[problem.predictions()[j].landmark].lastUpdateTravel;
    const bool betweenUpdates =
        spaced && lastTravel && travel_ - *lastTravel < options_.pointUpdateTravelM;
    if (!everyPairing && isPoint && !betweenUpdates &&
        points >= std::size_t(options_.maxPointUpdatesPerStep))
      continue;
    if (!everyPairing && !isPoint && lines >= std::size_t(options_.maxLineUpdatesPerStep)) continue;
    // The step's own association of a sighting this uncertain updates nothing (a local-map
    // match, everyPairing, recognised it together with others): max_pairing_sigma_m.
    if (!everyPairing && options_.maxPairingSigmaM > 0)
    {
      const Matrix2 S = problem.innovationCovariance(i, j);
      const double largest = isPoint ? Eigen::SelfAdjointEigenSolver<Matrix2>(S).eigenvalues().maxCoeff() : S(0, 0);
      if (!(std::sqrt(largest) <= options_.maxPairingSigmaM)) continue;
    }
    const auto& last = landmarks_[problem.predictions()[j].landmark].lastUpdateStep;
    if (isPoint && last && step_ < *last + std::size_t(options_.pointUpdateIntervalSteps)) continue;
    if (!betweenUpdates) (isPoint ? points : lines)++;
    PendingUpdate u;
    u.landmark = problem.predictions()[j].landmark;
    u.measurement = m;
    u.betweenUpdates = betweenUpdates;
    if (isPoint)
    {
      const double factor =
          spaced && !betweenUpdates ? 1.0 : correlationFactor(landmarks_[u.landmark]);
      u.addedCovariance = (factor - 1.0) * m.covariance;
      // The update's noise includes the radius's (problem's S already does); the smoother,
      // which estimates the radius itself, is given the covariance without it.
      u.measurement.covariance += u.addedCovariance + problem.predictions()[j].modelCovariance;
      u.modelCovariance = problem.predictions()[j].modelCovariance;
    }
    else
    {
      // A line's sightings within line_correlation_travel_m count together as one.
      u.addedCovariance = (correlationFactor(landmarks_[u.landmark]) - 1.0) * m.covariance;
      u.measurement.covariance += u.addedCovariance;
    }
    u.linearisedPrediction = problem.predictions()[j].prediction.h;
    // The innovation and its bounds before the update (the problem's covariance view is not
    // valid after the update: adding landmarks reallocates the base class's matrix).
    u.innovation = problem.innovation(i, j);
    const Matrix2 alone = problem.innovationCovariance(i, j), S = alone + u.addedCovariance;
    u.bound2Sigma = Vector2(2 * std::sqrt(S(0, 0)), 2 * std::sqrt(S(1, 1)));
    u.bound2SigmaAlone = Vector2(2 * std::sqrt(alone(0, 0)), 2 * std::sqrt(alone(1, 1)));
    if (betweenUpdates || (isPoint ? pointUpdatedByReadings(u.landmark) : lineReadings()))
    {
      // The readings update the landmark (updateWithReadings), or it is between updates.
      recordedOnly_.push_back(u);
      if (everyPairing && !isPoint && options_.localMatchGatesWallReadings) matchedWalls_.push_back(u.landmark);
      continue;
    }
    updateOfLandmark_[u.landmark] = updates_.size();
    updates_.push_back(u);
    updatePairs_.emplace_back(i, j);
  }
  // The point features that update (with point_updates = readings, those of the cylinders
  // thicker than point_readings_max_radius_m); the readings' updates are counted as they run.
  report.pointUpdates = std::size_t(std::count_if(updates_.begin(), updates_.end(), [](const PendingUpdate& u) {
    return u.measurement.type == results::LandmarkType::Point;
  }));
  report.lineUpdates = lines - std::size_t(std::count_if(recordedOnly_.begin(), recordedOnly_.end(), [](const PendingUpdate& r) {
                         return r.measurement.type == results::LandmarkType::Line;
                       }));
  computeWhitening(problem);
}

double EkfSlamFilter::correlationTravel(results::LandmarkType type) const
{
  return type == results::LandmarkType::Point ? options_.pointCorrelationTravelM
                                              : options_.lineCorrelationTravelM;
}

double EkfSlamFilter::correlationFactor(const LandmarkInfo& landmark) const
{
  const double window = correlationTravel(landmark.type);
  if (window <= 0) return 1.0;
  const auto sharing =
      std::count_if(landmark.recentUpdateTravel.begin(), landmark.recentUpdateTravel.end(),
                    [&](double t) { return travel_ - t < window; });
  return 1.0 + double(sharing);
}

void EkfSlamFilter::recordUpdateTravel(LandmarkInfo& landmark) const
{
  const double window = correlationTravel(landmark.type);
  if (window <= 0) return;
  landmark.recentUpdateTravel.push_back(travel_);
  while (!landmark.recentUpdateTravel.empty() &&
         travel_ - landmark.recentUpdateTravel.front() >= window)
    landmark.recentUpdateTravel.pop_front();
}

void EkfSlamFilter::computeWhitening(const AssociationProblem& problem)
{
  for (std::size_t k = 0; k < updates_.size(); ++k)
  {
    const auto [i, j] = updatePairs_[k];
    const Eigen::LLT<Matrix2> factor(updates_[k].measurement.covariance);
    const Matrix2 whiten = factor.matrixL().solve(Matrix2::Identity());
    // The innovation covariance this observation will have when its turn comes: conditioned
    // on the observations the sequential update processes before it (a Schur complement).
    Matrix2 S = problem.innovationCovariance(i, j) + updates_[k].addedCovariance;
    if (k > 0)
    {
      const std::vector<std::pair<std::size_t, std::size_t>> earlier(updatePairs_.begin(),
                                                                      updatePairs_.begin() + long(k));
      Eigen::MatrixXd cross(2, 2 * k);
      for (std::size_t l = 0; l < k; ++l)
        cross.block<2, 2>(0, Eigen::Index(2 * l)) =
            problem.predictionCrossCovariance(j, earlier[l].second);
      Eigen::MatrixXd earlierJointS = problem.jointInnovationCovariance(earlier);
      for (std::size_t l = 0; l < k; ++l)
        earlierJointS.block<2, 2>(Eigen::Index(2 * l), Eigen::Index(2 * l)) += updates_[l].addedCovariance;
      const Eigen::LDLT<Eigen::MatrixXd> earlierS(earlierJointS);
      S -= cross * earlierS.solve(cross.transpose());
    }
    const Eigen::SelfAdjointEigenSolver<Matrix2> eigen(whiten * S * whiten.transpose());
    updates_[k].whitening = eigen.eigenvectors().transpose() * whiten;
  }
}

void EkfSlamFilter::handleUnpaired(const AssociationProblem& problem, const JcbbResult& result,
                                   const std::vector<Segment>& segments, StepReport& report,
                                   std::size_t ownMeasurements)
{
  tentative_.expire(step_);
  const double ambiguityGate = chiSquareQuantile(options_.newLandmarkChi2Probability, 2);
  for (std::size_t i = 0; i < ownMeasurements; ++i)
  {
    if (result.pairing[i]) continue;
    // A measurement that nearly fits a map landmark is more likely a poor sighting of it than a
    // new landmark: it must not start a duplicate.
    bool ambiguous = false;
    for (std::size_t j = 0; j < problem.predictions().size() && !ambiguous; ++j)
      ambiguous = problem.allowed(i, j) && problem.individualDistance(i, j) < ambiguityGate;
    const Measurement& m = problem.measurements()[i];
    const bool isPoint = m.type == results::LandmarkType::Point;
    // An ambiguous wall piece still goes to the retrace test with retrace_ambiguous_lines: it
    // starts nothing either way, but when it lies on a map line it shows more of that wall.
    const InitialisedLandmark world = isPoint ? pointFromMeasurement(robotState(), m.z)
                                              : lineFromMeasurement(robotState(), m.z);
    if (ambiguous && (isPoint || !options_.retraceAmbiguousLines)) continue;
    const Segment worldSegment = isPoint ? Segment{} : toWorld(segments[i]);
    if (!isPoint)
      if (const auto wall = retracedMapLine(world.y, worldSegment))
      {
        // It shows more of that wall (as a paired sighting would), so that the following
        // pieces of the drive along it are recognised too.
        landmarks_[*wall].extent = grownExtent(landmarks_[*wall].extent, worldSegment, landmarkState(*wall));
        continue;
      }
    if (ambiguous) continue;
    const auto confirmed =
        tentative_.observe(m.type, world.y, worldSegment, step_, m.sightings, m.covariance);
    if (!confirmed) continue;
    // Two pieces of one wall confirmed in one step (a triplet line and a motion line, each
    // confirming its own tentative candidate) start one landmark: two would be a duplicate
    // the merge never joins (landmarks seen in the same step are not merged). The second
    // grows the first's extent.
    if (!isPoint && options_.joinNewWallPieces)
    {
      const Segment extent = grownExtent(confirmed->extent, worldSegment, confirmed->params);
      auto same = std::find_if(newLandmarks_.begin(), newLandmarks_.end(), [&](const PendingLandmark& n) {
        return n.measurement.type == results::LandmarkType::Line &&
               onWall(lineFromMeasurement(robotState(), n.measurement.z).y, n.extent, world.y, extent);
      });
      if (same != newLandmarks_.end())
      {
        same->extent = grownExtent(same->extent, extent, lineFromMeasurement(robotState(), same->measurement.z).y);
        ++report.newWallPiecesJoined;
        continue;
      }
    }
    PendingLandmark p;
    p.measurement = m;
    p.extent = isPoint ? Segment{} : grownExtent(confirmed->extent, worldSegment, confirmed->params);
    p.observations = 1;
    if (!isPoint) p.anchor = newWallAnchor();
    newLandmarks_.push_back(p);
    (isPoint ? report.pointsInitialised : report.linesInitialised)++;
  }
}

bool EkfSlamFilter::onWall(const Vector2& wall, const Segment& wallExtent, const Vector2& line,
                           const Segment& segment) const
{
  // Two faces of a room do not lie on top of each other: a wall piece that overlaps a line's
  // seen extent (or leaves at most line_extent_gap_m), runs within the retrace angle of it and
  // whose middle lies within the retrace offset of it is that wall. Compared where the piece is
  // seen (not by rho, the offset at the map origin, which a small angle error moves far), and
  // modulo the normal's sign.
  const double angle = std::abs(angleDifference(wall.y(), line.y()));
  const bool parallel = std::min(angle, kPi - angle) < degToRad(options_.retraceLineAlphaGateDeg);
  const Eigen::Vector2d middle = 0.5 * (segment.a + segment.b);
  const double offset = std::abs(middle.x() * std::cos(wall.y()) + middle.y() * std::sin(wall.y()) - wall.x());
  return parallel && offset < options_.retraceLineRhoGateM &&
         gapAlongLine(wallExtent, segment, wall) <= options_.lineExtentGapM;
}

std::optional<std::size_t> EkfSlamFilter::retracedMapLine(const Vector2& line,
                                                          const Segment& segment) const
{
  // A piece on a map line, seen when the filter's estimate had drifted past the association gate.
  for (std::size_t j = 0; j < landmarks_.size(); ++j)
    if (landmarks_[j].type == results::LandmarkType::Line && onSeenSide(j, robotState().head<2>()) &&
        onWall(landmarkState(j), landmarks_[j].extent, line, segment))
      return j;
  return std::nullopt;
}

Matrix2 EkfSlamFilter::smootherCovariance(const PendingUpdate& u) const
{
  // What the smoother is given: a point's features err alike over the correlation travel
  // (measured), so its inflation stays; a line's do not (tools/line_errors.py: independent
  // beyond one common bias), and the smoother, which linearises every sighting at the joint
  // optimum, takes each at the detector's covariance. The filter's line inflation stands for
  // what it loses relinearising at every step.
  return u.measurement.type == results::LandmarkType::Line ? Matrix2(u.measurement.covariance - u.addedCovariance)
                                                           : Matrix2(u.measurement.covariance - u.modelCovariance);
}

void EkfSlamFilter::finishStep(StepReport& report)
{
  for (const PendingUpdate& u : updates_)
  {
    LandmarkInfo& info = landmarks_[u.landmark];
    ++info.observations;
    info.lastUpdateStep = step_;
    info.lastUpdateTravel = travel_;
    recordUpdateTravel(info);
    report.innovations.push_back({step_, time_, info.id, info.type, u.innovation, u.bound2Sigma, 2, u.bound2SigmaAlone});
    report.associations.push_back(
        {step_, time_, info.id, info.type, u.measurement.z, smootherCovariance(u), false});
  }
  for (const PendingUpdate& u : recordedOnly_)
  {
    // As the features mode's update would have been, without the update itself.
    // A motion line that updated nothing does not count in a wall's correlation travel.
    LandmarkInfo& info = landmarks_[u.landmark];
    if (!u.betweenUpdates)
    {
      info.lastUpdateStep = step_;
      info.lastUpdateTravel = travel_;
    }
    if (info.type == results::LandmarkType::Point) recordUpdateTravel(info);
    report.associations.push_back({step_, time_, info.id, info.type, u.measurement.z, smootherCovariance(u), false});
  }
  for (const auto& r : newLandmarkRecords_) report.associations.push_back(r);
}

void EkfSlamFilter::growPairedLineExtents(const AssociationProblem& problem, const JcbbResult& result,
                                          const std::vector<Segment>& segments)
{
  // Every jointly compatible sighting of a wall shows more of it, also those the per-step
  // update limit leaves out of the update; otherwise a wall followed along would outrun its
  // own extent and be mapped again.
  for (std::size_t i = 0; i < result.pairing.size(); ++i)
  {
    if (!result.pairing[i] || problem.measurements()[i].type != results::LandmarkType::Line) continue;
    const std::size_t j = problem.predictions()[*result.pairing[i]].landmark;
    landmarks_[j].extent = grownExtent(landmarks_[j].extent, toWorld(segments[i]), landmarkState(j));
  }
}

std::vector<std::size_t> EkfSlamFilter::localGroup() const
{
  const Eigen::Vector2d robot = robotState().head<2>();
  std::vector<std::size_t> group;
  for (std::size_t j = 0; j < landmarks_.size(); ++j)
  {
    double distance = 0;
    if (landmarks_[j].type == results::LandmarkType::Point)
      distance = (landmarkState(j) - robot).norm();
    else
    {
      // To the seen extent of the wall (as a segment), not to its infinite line.
      const Segment& e = landmarks_[j].extent;
      const Eigen::Vector2d d = e.b - e.a;
      const double t = d.squaredNorm() > 0 ? std::clamp((robot - e.a).dot(d) / d.squaredNorm(), 0.0, 1.0) : 0.0;
      distance = (e.a + t * d - robot).norm();
    }
    if (distance <= options_.localMatchRadiusM) group.push_back(j);
  }
  return group;
}

EkfSlamFilter::LocalMatchTrigger EkfSlamFilter::localMatchWanted(const AssociationProblem& problem,
                                                                 const JcbbResult& result) const
{
  // Something must be left to recognise: an unpaired measurement of this step.
  const bool unpaired = std::any_of(result.pairing.begin(), result.pairing.end(),
                                    [](const auto& p) { return !p.has_value(); });
  if (!unpaired || problem.predictions().empty()) return LocalMatchTrigger::None;
  const Eigen::Matrix3d P = robotCovariance();
  if (std::sqrt(P(0, 0) + P(1, 1)) > options_.localMatchTriggerSigmaM) return LocalMatchTrigger::Sigma;
  // A wall beside the robot whose readings the drifted pose no longer passes
  // (SlamOptions::localMatchLostWallTravelM).
  if (lineReadings() && options_.localMatchLostWallTravelM > 0)
    for (std::size_t j : localGroup())
      if (landmarks_[j].type == results::LandmarkType::Line && wallLost(j)) return LocalMatchTrigger::LostWall;
  // A return: a landmark of the local group that was last seen long (in travel) ago.
  for (std::size_t j : localGroup())
    if (travel_ - landmarks_[j].lastSeenTravel >= options_.localMatchRevisitTravelM) return LocalMatchTrigger::Return;
  return LocalMatchTrigger::None;
}

bool EkfSlamFilter::recognisesReturn(const JcbbResult& stepResult, const JcbbResult& localResult,
                                     const std::vector<LandmarkPrediction>& group) const
{
  for (std::size_t i = 0; i < localResult.pairing.size(); ++i)
  {
    if (!localResult.pairing[i]) continue;
    const std::size_t j = group[*localResult.pairing[i]].landmark;
    // The step's own problem predicts every landmark, in order: its index is the landmark's.
    const bool stepPairedIt = i < stepResult.pairing.size() && stepResult.pairing[i] && *stepResult.pairing[i] == j;
    if (!stepPairedIt && travel_ - landmarks_[j].lastSeenTravel >= options_.localMatchRevisitTravelM) return true;
  }
  return false;
}

void EkfSlamFilter::markSeen(const AssociationProblem& problem, const JcbbResult& result)
{
  for (const auto& p : result.pairing)
    if (p)
    {
      LandmarkInfo& info = landmarks_[problem.predictions()[*p].landmark];
      if (info.seenSteps.empty() || info.seenSteps.back() != step_) info.seenSteps.push_back(step_);
      info.lastSeenTravel = travel_;
    }
}

std::pair<double, double> EkfSlamFilter::stateRadius(std::size_t index) const
{
  // As radiusRangeVariance reads it: the surface point seen until a fit is trusted.
  const LandmarkInfo& info = landmarks_[index];
  if (!cylinders() || info.type != results::LandmarkType::Point || !(info.radiusTrusted || info.savedRadius))
    return {0.0, 0.0};
  return {info.radius, info.radiusSigma};
}

EkfSlamFilter::MergeConstraint EkfSlamFilter::mergeConstraint(std::size_t a, std::size_t b) const
{
  const Vector2 ya = landmarkState(a), yb = landmarkState(b);
  if (landmarks_[a].type == results::LandmarkType::Point)
  {
    if (!cylinders()) return {ya - yb, Matrix2::Identity(), -Matrix2::Identity()};
    const auto [ra, sa] = stateRadius(a);
    const auto [rb, sb] = stateRadius(b);
    // Both surface points face the views of the thinner one (seen from where it was seen).
    const Vector2& view = (ra <= rb ? landmarks_[a] : landmarks_[b]).meanViewDirection;
    const Vector2 u = view.norm() > 0.5 ? Vector2(view.normalized()) : Vector2::Zero();
    // A radius's sigma counts as noise along u only for a radius it shows to be there (above
    // two sigmas): a fit to a corner's few sightings (r = 0.01 m, sigma 0.3 m) would otherwise
    // take two corners of a door recess 0.95 m apart for one cylinder (pioneer_corridor).
    const auto noise = [](double r, double s) { return r > 2 * s ? s * s : 0.0; };
    return {ya + ra * u - yb - rb * u, Matrix2::Identity(), -Matrix2::Identity(),
            (noise(ra, sa) + noise(rb, sb)) * u * u.transpose()};
  }
  // b in a's writing: g = ya - (-rho_b, alpha_b + pi) when their normals point apart.
  const Vector2 aligned = inWritingOf(yb, ya);
  const Vector2 d(ya.x() - aligned.x(), angleDifference(ya.y(), aligned.y()));
  const Matrix2 byB = writtenOpposite(yb, ya) ? Matrix2(Eigen::Vector2d(1.0, -1.0).asDiagonal())
                                              : Matrix2(-Matrix2::Identity());
  return {d, anchorJacobian(a, ya.y()), byB * anchorJacobian(b, yb.y())};
}

std::optional<double> EkfSlamFilter::mergeDistance(std::size_t a, std::size_t b, double lineGapM,
                                                   double gate) const
{
  const LandmarkInfo &la = landmarks_[a], &lb = landmarks_[b];
  if (la.type != lb.type) return std::nullopt;
  const bool isLine = la.type == results::LandmarkType::Line;
  // Cheap rejection first: walls far apart along their line (points: the distance bound below).
  if (isLine && gapAlongLine(la.extent, lb.extent, landmarkState(a)) > lineGapM)
    return std::nullopt;
  // The two faces of one slab (a thin partition's) are two walls.
  if (isLine && la.facing.dot(lb.facing) < 0) return std::nullopt;
  const auto [d, Ha, Hb, R] = mergeConstraint(a, b);
  const auto ia = Eigen::Index(landmarkOffset(a)), ib = Eigen::Index(landmarkOffset(b));
  const auto P = m_pkk.asEigen();
  const Matrix2 S = Ha * P.block<2, 2>(ia, ia) * Ha.transpose() + Hb * P.block<2, 2>(ib, ib) * Hb.transpose() +
                    Ha * P.block<2, 2>(ia, ib) * Hb.transpose() + Hb * P.block<2, 2>(ib, ia) * Ha.transpose() + R;
  // d^T S^-1 d >= |d|^2 / trace(S): most pairs fail this bound without a factorisation.
  if (d.squaredNorm() >= gate * S.trace()) return std::nullopt;
  const Eigen::LDLT<Matrix2> factor(S);
  if (factor.info() != Eigen::Success || !factor.isPositive()) return std::nullopt;
  const double d2 = d.dot(factor.solve(d));
  if (!(d2 < gate)) return std::nullopt;
  // Never seen in one step: two sightings at once are two things.
  std::vector<std::size_t> common;
  std::set_intersection(la.seenSteps.begin(), la.seenSteps.end(), lb.seenSteps.begin(),
                        lb.seenSteps.end(), std::back_inserter(common));
  if (!common.empty()) return std::nullopt;
  return d2;
}

std::vector<results::LandmarkMerge> EkfSlamFilter::finalMerges()
{
  if (frozen_ || !options_.mergeDuplicates || !(options_.finalMergeLineGapM > 0)) return {};
  return mergeDuplicates(options_.finalMergeLineGapM);
}

std::vector<results::LandmarkMerge> EkfSlamFilter::mergeDuplicates(double lineGapM)
{
  std::vector<results::LandmarkMerge> merges;
  const double gate = chiSquareQuantile(options_.mergeChi2Probability, 2);
  for (;;)
  {
    // The most compatible pair first; each merge changes the state, so test again after it.
    std::optional<std::pair<std::size_t, std::size_t>> best;
    double bestDistance = 0;
    for (std::size_t a = 0; a < landmarks_.size(); ++a)
      for (std::size_t b = a + 1; b < landmarks_.size(); ++b)
        if (const auto d2 = mergeDistance(a, b, lineGapM, gate); d2 && (!best || *d2 < bestDistance))
          best = {a, b}, bestDistance = *d2;
    if (!best) break;
    // The older landmark (lower index, created first) survives, unless the younger is a
    // cylinder of a larger radius: the survivor's entry stays in the state, and a centre
    // with its radius stands for a surface point, not the other way round.
    auto [into, absorbed] = *best;
    if (stateRadius(absorbed).first > stateRadius(into).first) std::swap(into, absorbed);
    merges.push_back({step_, time_, landmarks_[absorbed].id, landmarks_[into].id});
    mergeInto(into, absorbed);
  }
  return merges;
}

void EkfSlamFilter::mergeInto(std::size_t into, std::size_t absorbed)
{
  // The constraint g(y_into, y_absorbed) = 0 as an observation, without noise but for what it
  // takes as known (R, a cylinder's radius): H = [.. Ha .. Hb ..], K = P H^T S^-1, x -= K d,
  // P -= K H P. Afterwards the two are one and the same random variable (up to R), so removing
  // the absorbed one's rows and columns loses nothing.
  const bool isLine = landmarks_[into].type == results::LandmarkType::Line;
  const auto ia = Eigen::Index(landmarkOffset(into)), ib = Eigen::Index(landmarkOffset(absorbed));
  const auto [d, Ha, Hb, R] = mergeConstraint(into, absorbed);
  Eigen::MatrixXd P = m_pkk.asEigen();
  Eigen::VectorXd x = m_xkk.asEigen();
  const Eigen::MatrixXd PHt = P.middleCols<2>(ia) * Ha.transpose() + P.middleCols<2>(ib) * Hb.transpose();  // P H^T
  const Matrix2 S = Ha * PHt.middleRows<2>(ia) + Hb * PHt.middleRows<2>(ib) + R;
  const Eigen::MatrixXd K = PHt * S.inverse();
  x -= K * d;
  P -= K * PHt.transpose();
  P = 0.5 * (P + P.transpose()).eval();
  // The merged line, for its extent below: read before the removal shifts the offsets (of
  // `into` too, were it after `absorbed`).
  const Vector2 mergedLandmark =
      isLine ? unanchored(x.segment<2>(ia), landmarks_[into].anchor) : Vector2(x.segment<2>(ia));
  // Remove the absorbed landmark's two rows and columns.
  const Eigen::Index n = P.rows(), tail = n - ib - 2;
  Eigen::MatrixXd kept(n - 2, n - 2);
  kept.topLeftCorner(ib, ib) = P.topLeftCorner(ib, ib);
  kept.topRightCorner(ib, tail) = P.topRightCorner(ib, tail);
  kept.bottomLeftCorner(tail, ib) = P.bottomLeftCorner(tail, ib);
  kept.bottomRightCorner(tail, tail) = P.bottomRightCorner(tail, tail);
  Eigen::VectorXd keptX(n - 2);
  keptX.head(ib) = x.head(ib);
  keptX.tail(tail) = x.tail(tail);
  m_xkk.resize(std::size_t(n - 2));
  m_xkk.asEigen() = keptX;
  m_pkk.setSize(std::size_t(n - 2), std::size_t(n - 2));
  m_pkk.asEigen() = kept;

  // The book-keeping: one landmark with both histories.
  LandmarkInfo& survivor = landmarks_[into];
  const LandmarkInfo& gone = landmarks_[absorbed];
  survivor.observations += gone.observations;
  if (isLine) survivor.extent = grownExtent(survivor.extent, gone.extent, mergedLandmark);
  if (isLine) survivor.openings.insert(survivor.openings.end(), gone.openings.begin(), gone.openings.end());
  survivor.squared = survivor.squared || gone.squared;
  survivor.slabbed = survivor.slabbed || gone.slabbed;
  std::vector<std::size_t> steps;
  std::merge(survivor.seenSteps.begin(), survivor.seenSteps.end(), gone.seenSteps.begin(),
             gone.seenSteps.end(), std::back_inserter(steps));
  survivor.seenSteps = std::move(steps);
  survivor.lastSeenTravel = std::max(survivor.lastSeenTravel, gone.lastSeenTravel);
  if (gone.lastUpdateStep && (!survivor.lastUpdateStep || *gone.lastUpdateStep > *survivor.lastUpdateStep))
  {
    survivor.lastUpdateStep = gone.lastUpdateStep;
    survivor.lastUpdateTravel = gone.lastUpdateTravel;
  }
  for (double t : gone.recentUpdateTravel) survivor.recentUpdateTravel.push_back(t);
  for (double t : gone.recentReadingTravel) survivor.recentReadingTravel.push_back(t);
  std::sort(survivor.recentReadingTravel.begin(), survivor.recentReadingTravel.end());
  survivor.views.insert(survivor.views.end(), gone.views.begin(), gone.views.end());
  survivor.viewVarianceSum += gone.viewVarianceSum;
  std::sort(survivor.recentUpdateTravel.begin(), survivor.recentUpdateTravel.end());
  landmarks_.erase(landmarks_.begin() + long(absorbed));
  const std::size_t survivorIndex = absorbed < into ? into - 1 : into;
  // Only now: the normalisation wraps the angle of each line by landmarks_, which must list
  // the landmarks of the shrunk state (before the erase it wrapped, from the absorbed one on,
  // the next landmark's second entry by the type of the one before it, and past the end of
  // the state: at 16 entries that is the state vector's size field).
  OnNormalizeStateVector();
  if (!isLine && cylinders()) refitRadius(survivorIndex);
}

void EkfSlamFilter::checkHealth(bool stepDone)
{
  if (stepDone)
    guard_.afterStep(m_xkk.asEigen(), m_pkk.asEigen(), step_, time_, stepsProcessed_);
  else
    guard_.quick(m_xkk.asEigen(), m_pkk.asEigen(), step_, time_);
}

// ---------------------------------------------------------------------------------------------
// CKalmanFilterCapable's interface.

void EkfSlamFilter::OnGetAction(KFArray_ACT& u) const
{
  for (int k = 0; k < 3; ++k) u[k] = phase_ == Phase::Predict ? increment_[k] : 0.0;
}

void EkfSlamFilter::OnTransitionModel(const KFArray_ACT& u, KFArray_VEH& x, bool& skipPrediction) const
{
  const double c = std::cos(x[2]), s = std::sin(x[2]);
  x[0] += c * u[0] - s * u[1];
  x[1] += s * u[0] + c * u[1];
  // The odometry's turn, corrected by the estimated scale error of its turns and by the
  // heading drift of its forward travel.
  x[2] = wrapToPi(x[2] + u[2] * (1.0 + x[kTurnScaleError]) + u[0] * x[kHeadingDrift]);
  // The update iteration must not predict a second time.
  skipPrediction = phase_ == Phase::Update;
}

void EkfSlamFilter::OnTransitionJacobian(KFMatrix_VxV& F) const
{
  const double c = std::cos(m_xkk[2]), s = std::sin(m_xkk[2]);
  const Eigen::Vector3d& u = increment_;
  F.setIdentity();
  // d(position)/d(theta) = J (p_{k+1|k} - p_{k|k}) with J the 90-degree rotation: the world
  // increment R(theta) u turned by 90 degrees.
  F(0, 2) = -s * u[0] - c * u[1];
  F(1, 2) = c * u[0] - s * u[1];
  if (options_.jacobians != JacobianPoint::Current)
  {
    // First estimates: J (p_{k+1|k} - p_{k|k-1}), both predictions (Huang et al. 2008),
    // i.e. the above plus the correction the last update made to the position.
    F(0, 2) -= m_xkk[1] - predictedRobot_.y();
    F(1, 2) += m_xkk[0] - predictedRobot_.x();
  }
  F(2, kTurnScaleError) = u[2];
  F(2, kHeadingDrift) = u[0];
}

void EkfSlamFilter::OnTransitionNoise(KFMatrix_VxV& Q) const
{
  // The increment's noise is given in the robot frame at the start of the increment; rotate it
  // into the world frame: Q = G U G^T with G = d(x (+) u)/du.
  const double theta = m_xkk[2];
  Eigen::Matrix3d G = Eigen::Matrix3d::Identity();
  G.block<2, 2>(0, 0) = Eigen::Rotation2Dd(theta).toRotationMatrix();
  const Eigen::Matrix3d U = odometryNoise_.incrementCovariance(increment_[0], increment_[1], increment_[2]);
  Q.setZero();  // the scale errors are calibration constants: no process noise
  Q.asEigen().block<3, 3>(0, 0) = G * U * G.transpose();
}

void EkfSlamFilter::OnPreComputingPredictions(const vector_KFArray_OBS&,
                                              std::vector<size_t>& toPredict) const
{
  // The base class only needs the landmarks being updated: association is done before, by JCBB.
  toPredict.clear();
  if (phase_ == Phase::Update)
    for (const auto& u : updates_) toPredict.push_back(u.landmark);
}

void EkfSlamFilter::OnGetObservationNoise(KFMatrix_OxO& R) const
{
  // Every observation is whitened by its own covariance: the noise is then the identity.
  R.setIdentity();
}

void EkfSlamFilter::OnGetObservationsAndDataAssociation(
    vector_KFArray_OBS& z, std::vector<int>& association, const vector_KFArray_OBS&,
    const KFMatrix&, const std::vector<size_t>&, const KFMatrix_OxO&)
{
  z.clear();
  association.clear();
  if (phase_ != Phase::Update) return;
  for (const auto& u : updates_)
  {
    // Whiten the measurement taken as h + wrapped innovation, so that the base class's plain
    // subtraction z' - h' never meets an angle jump.
    const bool isLine = u.measurement.type == results::LandmarkType::Line;
    const Vector2 unwrapped =
        u.linearisedPrediction + innovation(isLine, u.measurement.z, u.linearisedPrediction);
    KFArray_OBS whitened;
    whitened.asEigen() = u.whitening * unwrapped;
    z.push_back(whitened);
    association.push_back(int(u.landmark));
  }
  for (const auto& n : newLandmarks_)
  {
    KFArray_OBS raw;
    raw.asEigen() = n.measurement.z;
    z.push_back(raw);
    association.push_back(-1);
  }
}

void EkfSlamFilter::OnObservationModel(const std::vector<size_t>& indices,
                                       vector_KFArray_OBS& predictions) const
{
  predictions.resize(indices.size());
  for (std::size_t k = 0; k < indices.size(); ++k)
  {
    Vector2 h = predictRaw(indices[k]).h;
    const auto pending = updateOfLandmark_.find(indices[k]);
    if (phase_ == Phase::Update && pending != updateOfLandmark_.end())
    {
      const PendingUpdate& u = updates_[pending->second];
      if (u.measurement.type == results::LandmarkType::Line)
        h.y() = u.linearisedPrediction.y() + angleDifference(h.y(), u.linearisedPrediction.y());
      h = u.whitening * h;
    }
    predictions[k].asEigen() = h;
  }
}

void EkfSlamFilter::OnObservationJacobians(size_t index, KFMatrix_OxV& Hx, KFMatrix_OxF& Hy) const
{
  const PredictedMeasurement p = predictRaw(index);
  Matrix2 W = Matrix2::Identity();
  const auto pending = updateOfLandmark_.find(index);
  if (phase_ == Phase::Update && pending != updateOfLandmark_.end())
    W = updates_[pending->second].whitening;
  Hx.setZero();  // neither scale error enters a feature
  Hx.asEigen().block<2, 3>(0, 0) = W * p.dhByRobot;
  Hy.asEigen() = W * p.dhByLandmark;
}

void EkfSlamFilter::OnSubstractObservationVectors(KFArray_OBS& a, const KFArray_OBS& b) const
{
  // Both are whitened and already unwrapped around the same linearisation point.
  a -= b;
}

void EkfSlamFilter::OnInverseObservationModel(const KFArray_OBS& z, KFArray_FEAT& yn,
                                              KFMatrix_FxV& dyn_dxv, KFMatrix_FxO& dyn_dhn,
                                              KFMatrix_FxF& dyn_dhn_R_dyn_dhnT,
                                              bool& useJacobian) const
{
  // The base class adds new landmarks in the order of the observations we returned.
  if (nextNewLandmark_ >= newLandmarks_.size())
    throw std::logic_error("EKF: the base class asked for a landmark that was not confirmed");
  const PendingLandmark& n = newLandmarks_[nextNewLandmark_++];
  if ((z.asEigen() - n.measurement.z).norm() > 1e-12)
    throw std::logic_error("EKF: new landmark observations arrived out of order");
  const InitialisedLandmark l = n.measurement.type == results::LandmarkType::Point
                                    ? pointFromMeasurement(robotState(), n.measurement.z)
                                    : lineFromMeasurement(robotState(), n.measurement.z);
  // A wall enters the state written about its anchor (a constant): y = (rho - n . a, alpha),
  // whose Jacobians are the filter frame's times d y / d(rho, alpha).
  const Matrix2 toState = n.measurement.type == results::LandmarkType::Point
                              ? Matrix2(Matrix2::Identity())
                              : anchorJacobianAt(l.y.y(), -n.anchor);
  yn.asEigen() = n.measurement.type == results::LandmarkType::Point ? l.y : anchoredAt(l.y, n.anchor);
  dyn_dxv.setZero();
  dyn_dxv.asEigen().block<2, 3>(0, 0) = toState * l.dgByRobot;
  if (options_.jacobians != JacobianPoint::Current)
  {
    // The new landmark's dependence on the robot at the robot position's first estimate (this
    // step's prediction; the update has moved it since): the Jacobian of the same inverse model
    // from there, at the measurement that gives the same landmark. Then a rotation or
    // translation of the whole map, robot and landmark alike, is no more observable after the
    // landmark joins than before (dg/dx N_robot = N_landmark, Huang et al. 2008).
    Eigen::Vector3d firstRobot = robotState();
    firstRobot.head<2>() = predictedRobot_.head<2>();
    const bool isPoint = n.measurement.type == results::LandmarkType::Point;
    const Vector2 z = isPoint ? predictPoint(firstRobot, l.y).h : predictLine(firstRobot, l.y).h;
    dyn_dxv.asEigen().block<2, 3>(0, 0) = toState * (isPoint ? pointFromMeasurement(firstRobot, z).dgByRobot
                                                             : lineFromMeasurement(firstRobot, z).dgByRobot);
  }
  const Matrix2 byMeasurement = toState * l.dgByMeasurement;
  dyn_dhn.asEigen() = byMeasurement;
  // This observation's own covariance, not the identity the whitened updates use.
  dyn_dhn_R_dyn_dhnT.asEigen() = byMeasurement * n.measurement.covariance * byMeasurement.transpose();
  useJacobian = false;
}

void EkfSlamFilter::OnNewLandmarkAddedToMap(size_t observationIndex, size_t landmarkIndex)
{
  const PendingLandmark& n = newLandmarks_.at(observationIndex - updates_.size());
  if (landmarkIndex != landmarks_.size())
    throw std::logic_error("EKF: the base class numbered a new landmark unexpectedly");
  LandmarkInfo info;
  info.type = n.measurement.type;
  info.extent = n.extent;
  info.observations = n.observations;
  info.id = nextId_++;
  info.seenSteps = {step_};
  info.lastSeenTravel = travel_;
  // The base class appends the landmark after this call, at the value OnInverseObservationModel
  // gave it (the same robot state, after this step's update).
  info.firstEstimate = n.measurement.type == results::LandmarkType::Point
                           ? pointFromMeasurement(robotState(), n.measurement.z).y
                           : lineFromMeasurement(robotState(), n.measurement.z).y;
  if (info.type == results::LandmarkType::Line)
  {
    // The robot is on the side of the wall it sees.
    const Vector2 normal(std::cos(info.firstEstimate.y()), std::sin(info.firstEstimate.y()));
    info.facing = robotState().head<2>().dot(normal) >= info.firstEstimate.x() ? normal : Vector2(-normal);
    info.anchor = n.anchor;
    info.firstEstimate = anchoredAt(info.firstEstimate, n.anchor);
  }
  landmarks_.push_back(info);
  if (n.measurement.type == results::LandmarkType::Point && cylinders())
  {
    // The first sighting; the landmark starts at its surface point, seen from its viewpoint.
    addCylinderView(landmarks_.size() - 1, n.measurement.z, 0.5 * n.measurement.covariance.trace());
    const CylinderView& first = landmarks_.back().views.back();
    if ((first.viewpoint - first.surface).norm() > 0)
      landmarks_.back().meanViewDirection = (first.viewpoint - first.surface).normalized();
  }
  newLandmarkRecords_.push_back({step_, time_, info.id, n.measurement.type, n.measurement.z,
                                 n.measurement.covariance, true});
}

void EkfSlamFilter::OnNormalizeStateVector()
{
  if (std::size_t(m_xkk.size()) != landmarkOffset(landmarks_.size()))
    throw std::logic_error("EKF: the state vector has " + std::to_string(m_xkk.size()) +
                           " entries, the landmark list " + std::to_string(landmarks_.size()) +
                           " landmarks");
  m_xkk[2] = wrapToPi(m_xkk[2]);
  for (std::size_t j = 0; j < landmarks_.size(); ++j)
    if (landmarks_[j].type == results::LandmarkType::Line)
      m_xkk[landmarkOffset(j) + 1] = wrapToPi(m_xkk[landmarkOffset(j) + 1]);
}

}  // namespace sonarslam::slam
