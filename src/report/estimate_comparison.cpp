#include "json_values.h"
#include "quantity.h"

#include <sonarslam/core/angle.h>
#include "report/estimate_comparison.h"
#include "report/trajectory_error.h"

#include <algorithm>
#include <cmath>
#include <map>

namespace sonarslam::report
{
std::optional<TrajectoryDifference> compareTrajectories(
    const std::vector<results::StampedPose>& estimate, const std::vector<results::StampedPose>& reference)
{
  const auto errors = trajectoryErrors(estimate, reference);
  if (errors.empty()) return std::nullopt;
  TrajectoryDifference d;
  d.poses = errors.size();
  double positionSquares = 0, headingSquares = 0;
  for (const auto& e : errors)
  {
    const double distance = std::hypot(e.dx, e.dy);
    positionSquares += distance * distance;
    headingSquares += e.dtheta * e.dtheta;
    d.largestPositionM = std::max(d.largestPositionM, distance);
  }
  d.rmsPositionM = std::sqrt(positionSquares / errors.size());
  d.rmsHeadingDeg = radToDeg(std::sqrt(headingSquares / errors.size()));
  d.finalXMm = 1000 * std::abs(errors.back().dx);
  d.finalYMm = 1000 * std::abs(errors.back().dy);
  d.finalHeadingDeg = radToDeg(std::abs(errors.back().dtheta));
  return d;
}

LineDifference lineDifference(double rhoA, double alphaA, double rhoB, double alphaB)
{
  const LineDifference same{rhoA - rhoB, angleDifference(alphaA, alphaB)};
  const LineDifference flipped{rhoA + rhoB, angleDifference(alphaA, alphaB + kPi)};
  return std::abs(same.angle) <= std::abs(flipped.angle) ? same : flipped;
}

MapDifference compareMaps(const std::vector<results::Landmark>& a, const std::vector<results::Landmark>& b)
{
  std::map<int, const results::Landmark*> byId;
  for (const auto& landmark : b) byId[landmark.id] = &landmark;
  MapDifference d;
  double pointSquares = 0, offsetSquares = 0, angleSquares = 0;
  std::size_t paired = 0;
  for (const auto& landmark : a)
  {
    const auto partner = byId.find(landmark.id);
    if (partner == byId.end() || partner->second->type != landmark.type) continue;
    const auto& p = landmark.params;
    const auto& q = partner->second->params;
    ++paired;
    if (landmark.type == results::LandmarkType::Point)
    {
      ++d.pairedPoints;
      pointSquares += std::pow(p[0] - q[0], 2) + std::pow(p[1] - q[1], 2);
    }
    else
    {
      ++d.pairedLines;
      const LineDifference line = lineDifference(p[0], p[1], q[0], q[1]);
      offsetSquares += line.offset * line.offset;
      angleSquares += line.angle * line.angle;
    }
  }
  d.unpaired = a.size() + b.size() - 2 * paired;
  if (d.pairedPoints) d.rmsPointDistanceM = std::sqrt(pointSquares / d.pairedPoints);
  if (d.pairedLines)
  {
    d.rmsLineOffsetM = std::sqrt(offsetSquares / d.pairedLines);
    d.rmsLineAngleDeg = radToDeg(std::sqrt(angleSquares / d.pairedLines));
  }
  return d;
}

namespace
{
std::string metres(double value) { return formatQuantity(value, Unit::Metres); }
}  // namespace

std::string comparisonVerdict(double ekfAte, double smootherAte, std::optional<double> oracleAte)
{
  // The ratio of the online to the offline ATE says how much the filter's one pass, its
  // linearisation and its jumps at re-observations cost; the oracle separates what its
  // association choices cost from what estimation costs.
  const double ratio = ekfAte / smootherAte;
  std::string text;
  if (ratio < 1.0)
    text = "The EKF's ATE (" + metres(ekfAte) + ") is below the smoother's (" +
           metres(smootherAte) +
           "): the optimum of the same factors is further from the truth than the filter, so "
           "the factors themselves (biased measurements, odometry weights, the robust loss) "
           "do not describe this run well.";
  else if (ratio <= 1.1)
    text = "The EKF comes within 10 % of the offline optimum (ATE " + metres(ekfAte) +
           " against " + metres(smootherAte) +
           "): on this run the filter loses little by using each measurement once and "
           "linearising at its current estimate; the run has few or weak re-observations for "
           "the smoother to spread over the past.";
  else
    text = "The EKF's ATE is " + formatQuantity(ratio, Unit::Ratio) + " times the offline optimum's (" +
           metres(ekfAte) + " against " + metres(smootherAte) +
           "): the filter corrects its pose in jumps at re-observations, the smoother "
           "spreads each correction over the whole past.";
  if (oracleAte)
  {
    if (*oracleAte < 0.9 * smootherAte)
      text += " With the true associations the smoother reaches " + metres(*oracleAte) +
              ": the EKF's association choices (wrong pairings, landmarks mapped twice) cost " +
              metres(smootherAte - *oracleAte) + " of ATE.";
    else
      text += " With the true associations the smoother reaches " + metres(*oracleAte) +
              ", no better: the EKF's data association costs nothing here, the remaining "
              "error is in the measurements and the estimation.";
  }
  return text;
}

}  // namespace sonarslam::report
