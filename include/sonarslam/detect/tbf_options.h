#pragma once
/// The options of the TBF point detector ([tbf]) and of wall rejection ([wall_rejection]).

#include <sonarslam/core/angle.h>
#include <sonarslam/detect/arc_window.h>
#include <sonarslam/detect/triplet_classifier.h>

#include <mrpt/config/CLoadableOptions.h>

#include <optional>
#include <string>

namespace sonarslam::detect
{
/// How a point feature's position is computed from its agreeing intersections.
enum class PointEstimateMethod
{
  Average,      ///< The paper's (and Wijk and Christensen's) mean of the intersections.
  LeastSquares  ///< Triangulation over the supporting arcs (falls back to the average).
};

/// `[tbf] position_estimate`.
inline constexpr EnumNames<PointEstimateMethod, 2> kPointEstimateMethodNames{
    {{"average", PointEstimateMethod::Average}, {"least_squares", PointEstimateMethod::LeastSquares}}};

/// Triangulation-based fusion with the paper's improvements 1 and 2 switchable. INI section
/// [tbf]; every value below is the default, equal to config/default.ini.
struct TbfOptions : public mrpt::config::CLoadableOptions
{
  /// arc_aperture_deg: full angular extent of an arc; auto (the default) takes the aperture
  /// the observation carries (CObservationRange::sensorConeApperture).
  std::optional<double> arcAperture;
  /// window_size: slots kept in the sliding window (a slot starts every d'_t of travel and
  /// holds at most one arc per transducer); auto (the default): windowSlotsFor(
  /// windowReadings, the share of slots that bring a transducer a fresh echo, measured as the
  /// run goes), so that each transducer keeps about window_readings fresh arcs.
  std::optional<int> windowSize;
  /// window_readings: fresh arcs per transducer the auto window keeps; 10 is the paper's
  /// window, 10 scans of a ring whose every sonar echoes anew at every scan.
  int windowReadings = 10;
  /// window_update = robot (eq. 3, improvement 2) | sensor (eq. 2, original TBF).
  WindowUpdateRule windowUpdate = WindowUpdateRule::RobotDisplacement;
  double minDisplacement = 0.05;        ///< min_displacement_m: d'_t (robot) or d_t (sensor).
  bool stableIntersections = true;      ///< stable_intersections: improvement 1 (eq. 1).
  double thetaT = degToRad(20.0);       ///< theta_t_deg: least intersection angle kept.
  int minIntersections = 2;             ///< min_intersections: agreeing ones for a feature.
  double clusterGate = 0.10;            ///< cluster_gate_m: agreement radius.
  /// position_estimate = average | least_squares.
  PointEstimateMethod estimate = PointEstimateMethod::Average;
  double rangeStd = 0.02;               ///< range_std_m: reading error for the LS covariance.
  double positionStdFloor = 0.02;       ///< position_std_floor_m: added to every covariance.
  /// reflector_radius_std_m: TBF finds the reflector's surface point facing the sensor, not
  /// its centre (a pole of radius r moves by up to 2r between opposite views); this much
  /// standard deviation is added along the sensor-to-feature direction only.
  double reflectorRadiusStd = 0.04;

  void loadFromConfigFile(const mrpt::config::CConfigFileBase& config,
                          const std::string& section) override;
  void saveToConfigFile(mrpt::config::CConfigFileBase& config,
                        const std::string& section) const override;
};

/// The auto window (window_size = auto): slots enough that each transducer keeps `readings`
/// fresh arcs when a fraction `freshShare` of the slots brings it a fresh echo:
/// readings / freshShare rounded to the nearest whole number, at most 1000 (the largest window_size). A ring that fires at
/// once and always echoes anew (freshShare 1) gets `readings` slots, the paper's window;
/// freshShare outside (0, 1] counts as 1 (nothing measured yet).
int windowSlotsFor(int readings, double freshShare);

/// Improvement 3 (paper section II-C): readings of adjacent-sonar triplets with similar ranges
/// are left out of the intersections; optionally also those of parallel neighbour pairs (see
/// readingsInParallelPairs). INI section [wall_rejection].
struct WallRejectionOptions : public mrpt::config::CLoadableOptions
{
  bool enabled = true;           ///< enabled
  RangeSimilarity similarity;    ///< range_tolerance_m, range_tolerance_fraction
  bool parallelPairs = true;     ///< parallel_pairs: also reject similar parallel pairs.
  /// parallel_pair_max_heading_gap_deg: neighbours this close in heading count as parallel.
  double parallelPairMaxHeadingGap = degToRad(5.0);
  /// motion_footprint: also reject the readings of a sonar that heard one surface, without a
  /// range jump, over more travel than its beam's footprint there (MotionLineDetector::
  /// wallReadings): a point reflector leaves the beam sooner. Works on the sonars the motion
  /// line detector watches ([motion_lines] sensors), as the Pioneer's side sonars.
  bool motionFootprint = true;

  void loadFromConfigFile(const mrpt::config::CConfigFileBase& config,
                          const std::string& section) override;
  void saveToConfigFile(mrpt::config::CConfigFileBase& config,
                        const std::string& section) const override;
};

}  // namespace sonarslam::detect
