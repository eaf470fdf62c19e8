#pragma once
/// The oracle: the same smoothing problem with the true data associations of a simulated run.

#include <sonarslam/core/pose.h>
#include <sonarslam/results/records.h>
#include <sonarslam/results/slam_csv.h>
#include <sonarslam/results/landmark.h>
#include <sonarslam/smooth/line_geometry.h>

#include <mrpt/config/CLoadableOptions.h>

#include <array>
#include <cstddef>
#include <vector>

namespace sonarslam::smooth
{
/// The true features of a simulated world, as the oracle needs them.
struct TrueFeatures
{
  std::vector<std::array<Point2, 2>> walls;  ///< Wall segments, world frame.
  std::vector<Point2> pointReflectors;       ///< Corners, edges and poles, world frame.
};

/// Gates of the oracle's matching (INI section `[smoother_oracle]`).
struct OracleOptions : public mrpt::config::CLoadableOptions
{
  /// A point measurement placed with the true pose belongs to the nearest true reflector
  /// within this distance (m).
  double pointGate = 0.3;
  /// A line measurement placed with the true pose belongs to the wall whose line is within
  /// these offset (m) and angle (rad) gates, the nearest in offset.
  double lineRhoGate = 0.3;
  double lineAlphaGate = 0.2617993877991494;  ///< line_alpha_gate_deg = 15
  /// How far (m) beyond a wall's end the foot of the perpendicular from the true robot
  /// position may fall: a sonar sees a wall along its normal, so the foot lies on the wall.
  double lineEndMargin = 0.3;

  void loadFromConfigFile(const mrpt::config::CConfigFileBase& source,
                          const std::string& section) override;
  void saveToConfigFile(mrpt::config::CConfigFileBase& target,
                        const std::string& section) const override;
};

/// The observations relabelled with true landmarks, and the landmarks' initial values.
struct OracleAssociations
{
  std::vector<results::Association> associations;  ///< Only the rows matched to a true feature.
  /// One landmark per true feature seen; initialised from its first observation placed with
  /// the initial (EKF) pose of that step, so the oracle starts where the EKF problem starts.
  /// A line's extent is its true wall (the oracle knows it; the smoother projects it onto the
  /// estimated line).
  std::vector<results::Landmark> landmarks;
  /// For each landmark (same order): index into TrueFeatures::pointReflectors or ::walls.
  std::vector<std::size_t> trueFeatureIndex;
  std::size_t unmatched = 0;  ///< Rows that matched no true feature (false detections).
  /// Matched rows whose true feature is not the one most rows of their EKF landmark point
  /// at: the EKF's association errors, as the oracle sees them.
  std::size_t associationErrors = 0;
  /// EKF landmarks beyond the first whose rows mostly point at a true feature another EKF
  /// landmark already stands for (the map holds that feature twice or more).
  std::size_t duplicatedLandmarks = 0;
};

/// Matches every row to the true feature its measurement points at (placed with the true pose
/// of its step). Point landmark ids are the reflector's index; line ids are
/// pointReflectors.size() + the wall's index. Throws std::invalid_argument when a row's step
/// has no true or initial pose.
OracleAssociations assignTrueAssociations(const std::vector<results::Association>& associations,
                                          const std::vector<Pose2>& truePoses,
                                          const std::vector<Pose2>& initialPoses,
                                          const TrueFeatures& world,
                                          const OracleOptions& options);

/// The raw readings relabelled with true landmarks.
struct OracleReadings
{
  /// The readings matched to a true feature the oracle has a landmark for, relabelled with
  /// that landmark's id.
  std::vector<results::ReadingUpdate> readings;
  std::size_t unmatched = 0;  ///< Readings that matched no true feature.
  /// True features that only readings were matched to (e.g. a stretch of a wall the EKF
  /// mapped as one with its neighbour, whose features were all the neighbour's): landmarks
  /// added to the oracle's, initialised as the EKF landmark of their first reading.
  std::size_t landmarksAdded = 0;
  /// Readings of a true feature without an oracle landmark whose EKF landmark is not in the
  /// EKF's map either (no initial value): left out.
  std::size_t withoutLandmark = 0;
  /// Matched readings whose true feature is not the one most readings of their EKF landmark
  /// point at (as OracleAssociations::associationErrors).
  std::size_t associationErrors = 0;
};

/// Matches every reading to the true feature it ranged, with the transducer placed at the
/// true pose of its step: a wall whose perpendicular distance from the transducer is within
/// line_rho_gate of the range, the foot of that perpendicular within line_end_margin of the
/// wall and the wall in front of the beam (its normal towards it within 45 degrees of the
/// axis), the nearest in range; or a point reflector within 45 degrees of the axis whose
/// distance is within point_gate of the range (a cylinder's radius is within the gate), the nearest in
/// range. The reading's type decides which. Ids are those of assignTrueAssociations; `oracle`
/// is its result for the same run, and gains a landmark for every true feature only readings
/// point at (initialised as the EKF landmark, in `ekfMap`, of its first reading; a wall's
/// extent is the true wall). Throws std::invalid_argument when a reading's step has no true
/// pose.
OracleReadings assignTrueReadings(const std::vector<results::ReadingUpdate>& readings,
                                  const std::vector<Pose2>& truePoses, const TrueFeatures& world,
                                  const OracleOptions& options, OracleAssociations& oracle,
                                  const std::vector<results::Landmark>& ekfMap);

}  // namespace sonarslam::smooth
