#include <sonarslam/core/angle.h>
#include "slam/tentative_landmarks.h"
#include <sonarslam/slam/slam_options.h>

#include <algorithm>
#include <cmath>

namespace sonarslam::slam
{
TentativeGates::TentativeGates(const SlamOptions& o)
    : confirmations(o.confirmations.value_or(autoConfirmations(1.0))),
      confirmationsAuto(!o.confirmations),
      maxAgeSteps(o.tentativeMaxAgeSteps.value_or(kAutoTentativeMaxAgeLooks)),
      ageInLooks(!o.tentativeMaxAgeSteps),
      pointGateM(o.tentativePointGateM),
      lineRhoGateM(o.tentativeLineRhoGateM),
      lineAlphaGateRad(degToRad(o.tentativeLineAlphaGateDeg)),
      lineExtentGapM(o.lineExtentGapM)
{
}

bool TentativeLandmarks::matches(const TentativeLandmark& candidate, results::LandmarkType type,
                                 const Eigen::Vector2d& params, const Segment& extent) const
{
  if (candidate.type != type) return false;
  if (type == results::LandmarkType::Point) return (candidate.params - params).norm() < gates_.pointGateM;
  const Eigen::Vector2d line = inWritingOf(params, candidate.params);
  return std::abs(candidate.params.x() - line.x()) < gates_.lineRhoGateM &&
         std::abs(angleDifference(candidate.params.y(), line.y())) < gates_.lineAlphaGateRad &&
         gapAlongLine(candidate.extent, extent, candidate.params) <= gates_.lineExtentGapM;
}

std::optional<TentativeLandmark> TentativeLandmarks::observe(results::LandmarkType type,
                                                             const Eigen::Vector2d& params,
                                                             const Segment& extent,
                                                             std::size_t step, int sightings,
                                                             const Eigen::Matrix2d& covariance)
{
  sightings = std::max(1, sightings);
  auto found = std::find_if(candidates_.begin(), candidates_.end(), [&](const auto& c) {
    return matches(c, type, params, extent);
  });
  if (found == candidates_.end())
  {
    TentativeLandmark fresh{type, params, sightings, step, looks_,
                            type == results::LandmarkType::Line ? projectedOntoLine(extent, params) : extent,
                            covariance};
    if (sightings < gates_.confirmations)
    {
      candidates_.push_back(fresh);
      return std::nullopt;
    }
    return fresh;
  }
  TentativeLandmark& c = *found;
  c.observations += sightings;
  c.lastSeenStep = step;
  c.lastSeenLook = looks_;
  c.measurementCovariance = covariance;
  // Running mean weighted by sightings; a line's angle through its wrapped difference.
  const double weight = double(sightings) / c.observations;
  if (type == results::LandmarkType::Point)
    c.params += weight * (params - c.params);
  else
  {
    const Eigen::Vector2d line = inWritingOf(params, c.params);
    c.params.x() += weight * (line.x() - c.params.x());
    c.params.y() = wrapToPi(c.params.y() + weight * angleDifference(line.y(), c.params.y()));
    c.extent = grownExtent(c.extent, extent, c.params);
  }
  if (c.observations < gates_.confirmations) return std::nullopt;
  TentativeLandmark confirmed = c;
  candidates_.erase(found);
  return confirmed;
}

void TentativeLandmarks::remove(std::size_t index)
{
  candidates_.erase(candidates_.begin() + long(index));
}

void TentativeLandmarks::expire(std::size_t step)
{
  candidates_.erase(std::remove_if(candidates_.begin(), candidates_.end(),
                                   [&](const auto& c) {
                                     if (gates_.ageInLooks)  // 1e-9: sums of shares of 1 are exact
                                       return looks_ - c.lastSeenLook > gates_.maxAgeSteps + 1e-9;
                                     return step > c.lastSeenStep + std::size_t(gates_.maxAgeSteps);
                                   }),
                    candidates_.end());
}

void TentativeLandmarks::advance(double freshEchoShare)
{
  looks_ += std::clamp(freshEchoShare, 0.0, 1.0);
  ++steps_;
  if (gates_.confirmationsAuto) gates_.confirmations = autoConfirmations(meanFreshEchoShare());
}

}  // namespace sonarslam::slam
