// EkfSlamFilter: the map as a whole: the local match on a return under large drift, and
// duplicated landmarks found and merged.

#include <sonarslam/core/angle.h>
#include "slam/chi_square.h"
#include "slam/ekf_slam_filter.h"
#include "slam/wall_anchor.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace sonarslam::slam
{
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

}  // namespace sonarslam::slam
