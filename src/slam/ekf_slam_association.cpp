// EkfSlamFilter: what a step's JCBB pairing becomes: the updates chosen, the measurements
// whitened, the unpaired ones made tentative or new landmarks, the paired walls' extents grown.

#include <sonarslam/core/angle.h>
#include "slam/chi_square.h"
#include "slam/ekf_slam_filter.h"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace sonarslam::slam
{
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

}  // namespace sonarslam::slam
