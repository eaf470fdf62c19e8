#pragma once
/// The online estimate against the offline optimum: how far the EKF's trajectory and map lie
/// from the smoother's, which needs no ground truth (so it works on real logs too).

#include <sonarslam/results/tum.h>
#include <sonarslam/results/landmark.h>

#include <optional>
#include <string>
#include <vector>

namespace sonarslam::report
{
/// How one trajectory differs from a reference, pose by pose (the reference interpolated at
/// each pose's time; no alignment: both are in the frame of the run's first pose).
struct TrajectoryDifference
{
  std::size_t poses = 0;        ///< Poses within the reference's time span.
  double rmsPositionM = 0;      ///< RMS of the position difference.
  double largestPositionM = 0;  ///< Its largest value.
  double rmsHeadingDeg = 0;     ///< RMS of the wrapped heading difference.
  double finalXMm = 0, finalYMm = 0, finalHeadingDeg = 0;  ///< |difference| at the last pose.
};

/// Nothing when no pose of `estimate` falls within the reference's time span.
std::optional<TrajectoryDifference> compareTrajectories(
    const std::vector<results::StampedPose>& estimate, const std::vector<results::StampedPose>& reference);

/// The difference of two lines (rho, alpha) as an offset (metres) and an angle (radians,
/// wrapped). A line has two parameterisations, (rho, alpha) and (-rho, alpha + pi); the one of
/// `b` closer in angle to `a` is used, so that the same line written two ways differs by zero.
struct LineDifference
{
  double offset = 0, angle = 0;
};
LineDifference lineDifference(double rhoA, double alphaA, double rhoB, double alphaB);

/// How two maps differ, landmark by landmark, pairing landmarks of equal id and type.
struct MapDifference
{
  std::size_t pairedPoints = 0, pairedLines = 0;
  std::size_t unpaired = 0;      ///< Landmarks of either map without a partner.
  double rmsPointDistanceM = 0;  ///< RMS distance between paired points.
  double rmsLineOffsetM = 0;     ///< RMS offset difference between paired lines.
  double rmsLineAngleDeg = 0;    ///< RMS angle difference between paired lines.
};
MapDifference compareMaps(const std::vector<results::Landmark>& a, const std::vector<results::Landmark>& b);

/// What the ATE of the online estimate against the offline optimum says about a run, in a
/// sentence for the report: below the optimum (the factors misdescribe the run), within 10 % of
/// it (little lost online), or k times it; with the oracle's ATE, whether the EKF's association
/// errors cost anything.
std::string comparisonVerdict(double ekfAte, double smootherAte, std::optional<double> oracleAte);

}  // namespace sonarslam::report
