#pragma once
/// Candidate landmarks waiting for enough consistent observations to enter the map.

#include <sonarslam/results/landmark.h>
#include "slam/line_extent.h"

#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <vector>

namespace sonarslam::slam
{
/// A candidate in the world frame: the running mean of its observations (at the pose
/// estimates they were made from), how often it was seen and, for a line, the seen segment.
struct TentativeLandmark
{
  results::LandmarkType type = results::LandmarkType::Point;
  Eigen::Vector2d params = Eigen::Vector2d::Zero();
  int observations = 0;
  std::size_t lastSeenStep = 0;
  double lastSeenLook = 0;  ///< TentativeLandmarks::looks() when last seen.
  Segment extent;  ///< Lines only.
  /// The robot-frame measurement covariance of its latest sighting (the local-map match
  /// offers a candidate to the association with it).
  Eigen::Matrix2d measurementCovariance = Eigen::Matrix2d::Identity();
};

struct SlamOptions;

/// Gates for recognising a new observation as another sighting of a candidate: the `[slam]`
/// tentative keys, read from SlamOptions (the one place their defaults are written).
struct TentativeGates
{
  explicit TentativeGates(const SlamOptions& options);

  int confirmations;
  /// confirmations = auto: TentativeLandmarks::advance() sets `confirmations` each step to
  /// autoConfirmations() of the run's mean fresh-echo share so far.
  bool confirmationsAuto;
  int maxAgeSteps;
  /// tentative_max_age_steps = auto: the age is counted in full-ring looks (each step adds its
  /// fresh-echo share, TentativeLandmarks::advance) instead of steps, and `maxAgeSteps` is in
  /// looks.
  bool ageInLooks;
  double pointGateM;
  double lineRhoGateM;
  double lineAlphaGateRad;
  double lineExtentGapM;
};

/// The tentative list of the paper's section IV practice: a single outlier never enters the
/// map; a landmark is initialised only after `confirmations` consistent sightings.
class TentativeLandmarks
{
 public:
  explicit TentativeLandmarks(const TentativeGates& gates) : gates_(gates) {}

  /// Records a sighting (world-frame parameters, and the world segment for a line) that
  /// stands for `sightings` (>= 1, see Measurement::sightings). Returns the candidate when
  /// this sighting completes its confirmations; it then leaves the list. `covariance` is the
  /// sighting's robot-frame measurement covariance.
  std::optional<TentativeLandmark> observe(results::LandmarkType type, const Eigen::Vector2d& params,
                                           const Segment& extent, std::size_t step,
                                           int sightings = 1,
                                           const Eigen::Matrix2d& covariance = Eigen::Matrix2d::Identity());

  /// Removes the candidate at `index` of candidates() (it was recognised as a mapped landmark).
  void remove(std::size_t index);

  /// Drops candidates not seen for more than maxAgeSteps before `step` (with ageInLooks: for
  /// more than maxAgeSteps full-ring looks before now).
  void expire(std::size_t step);

  /// Starts a step whose published ring held a share `freshEchoShare` (0..1) of fresh echoes:
  /// advances the look clock by it and, with confirmationsAuto, sets the confirmations.
  void advance(double freshEchoShare);

  double looks() const { return looks_; }  ///< Full-ring looks so far (sum of the shares).
  /// The mean fresh-echo share of the steps so far (1 before the first).
  double meanFreshEchoShare() const { return steps_ ? looks_ / double(steps_) : 1.0; }
  const TentativeGates& gates() const { return gates_; }

  const std::vector<TentativeLandmark>& candidates() const { return candidates_; }

  /// Whether a sighting (world-frame parameters, and the world segment for a line) is another
  /// sighting of `candidate`, the test observe() applies: within the point gate, or the line
  /// gates and the extent gap.
  bool matches(const TentativeLandmark& candidate, results::LandmarkType type,
               const Eigen::Vector2d& params, const Segment& extent) const;

 private:

  TentativeGates gates_;
  std::vector<TentativeLandmark> candidates_;
  double looks_ = 0;
  std::size_t steps_ = 0;
};

}  // namespace sonarslam::slam
