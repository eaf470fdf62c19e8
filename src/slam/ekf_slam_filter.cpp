// EkfSlamFilter: construction and a saved map, the state and its charts, the predicted
// measurements, one step, and CKalmanFilterCapable's interface. The rest of the class is in
// ekf_slam_cylinders.cpp (cylinder radii), ekf_slam_readings.cpp (updates with raw readings),
// ekf_slam_walls.cpp (the walls' geometry priors), ekf_slam_association.cpp (what a step's
// pairing becomes) and ekf_slam_map_upkeep.cpp (the local match and merging duplicates).

#include <sonarslam/core/angle.h>
#include "slam/chi_square.h"
#include "slam/divergence_guard.h"
#include "slam/ekf_slam_filter.h"
#include "slam/wall_anchor.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <tuple>

namespace sonarslam::slam
{
namespace
{
Eigen::Vector2d toVector(const Point2& p) { return {p.x, p.y}; }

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
