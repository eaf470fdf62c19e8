#pragma once
/// Line features from the current scan alone (paper section III).

#include <sonarslam/core/enum_names.h>
#include <sonarslam/core/angle.h>
#include <sonarslam/core/sonar_readings.h>
#include <sonarslam/core/sonar_scan.h>
#include <sonarslam/detect/chi_square_quantiles.h>
#include <sonarslam/detect/features.h>
#include <sonarslam/detect/triplet_classifier.h>

#include <mrpt/config/CLoadableOptions.h>

#include <optional>
#include <string>
#include <vector>

namespace sonarslam::detect
{
/// Which points the line is fitted to.
enum class LineFitMethod
{
  /// The paper's centreline model: each reading is a point on its sensor's axis. A specular
  /// wall returns the perpendicular distance, so the side points fall short of the wall.
  Centerline,
  /// The line tangent to the three range circles (the perpendicular-foot echo model).
  Tangent,
  /// The centreline fit's direction with the tangent model's offset (see fitLineHybrid).
  Hybrid
};

/// Where a triplet line's endpoints go (`[line_detector] extent`).
enum class LineExtent
{
  /// The feet of the perpendiculars from the three transducers onto the fitted line (the
  /// points whose echoes the perpendicular-echo model says were heard), the outermost two,
  /// each moved outwards by extent_margin_m. What the readings constrain: a specular wall
  /// answers from the foot only, so nothing was heard of the wall beyond the feet.
  Feet,
  /// Where the middle beam's edges (+-beam_aperture_deg / 2) meet the line (the paper's
  /// segment): 2 r tan(aperture / 2) long, 0.4 r on a 16-ring, whether or not the wall is.
  BeamEdges
};

/// `[line_detector] extent`.
inline constexpr EnumNames<LineExtent, 2> kLineExtentNames{
    {{"feet", LineExtent::Feet}, {"beam_edges", LineExtent::BeamEdges}}};

/// `[line_detector] fit`.
inline constexpr EnumNames<LineFitMethod, 3> kLineFitMethodNames{
    {{"centerline", LineFitMethod::Centerline},
     {"tangent", LineFitMethod::Tangent},
     {"hybrid", LineFitMethod::Hybrid}}};

/// Options of the line detector, INI section [line_detector]; defaults equal
/// config/default.ini.
struct LineDetectorOptions : public mrpt::config::CLoadableOptions
{
  bool enabled = true;                          ///< enabled
  LineFitMethod fit = LineFitMethod::Tangent;   ///< fit = centerline | tangent | hybrid
  /// extent = feet | beam_edges: the segment a triplet line reports (see LineExtent).
  LineExtent extent = LineExtent::Feet;
  /// extent_margin_m: with extent = feet, each end is moved this far outwards along the line.
  /// A reflector smaller than its echo's first Fresnel zone (radius sqrt(lambda d / 2), 5-8 cm
  /// for a 50 kHz Polaroid at 1-2 m) returns a weak echo, so the wall reaches about that far
  /// past each foot; the simulator's walls end exactly at the foot, where the margin is the
  /// error allowed.
  double extentMargin = 0.05;
  /// beam_aperture_deg: sets the endpoints with extent = beam_edges; auto (the default) takes
  /// the aperture the observation carries (CObservationRange::sensorConeApperture).
  std::optional<double> beamAperture;
  RangeSimilarity similarity{0.10, 0.05};       ///< range_tolerance_m, range_tolerance_fraction
  /// wall_lobe_deg: how far off its axis a transducer still hears a specular wall (the
  /// strong-echo lobe; about 27.5 degrees for the Polaroid and the Pioneer's transducers).
  double wallLobe = degToRad(27.5);
  /// max_normal_deviation_deg: the fitted normal may differ at most this much from the middle
  /// beam's axis. Three beams all hear a specular wall only when its normal lies within the
  /// wall lobe of both side axes, that is within (wall lobe - heading gap) of the middle axis:
  /// 5 degrees on a 16-ring (22.5 degree gaps), 7.5 on the Pioneer's 20 degree front gaps, 12.5
  /// on a 24-ring. auto (the default) computes that per triplet from the ring's headings. A
  /// triplet whose gap reaches the lobe (the Pioneer's 40 degree gaps at +-50 degrees) gives no
  /// line, with either setting. A tangent fit further off is range noise turning the side sonars' short baseline.
  std::optional<double> maxNormalDeviation;
  /// rangeSigma(range_std_m, range_std_fraction, range) = sqrt(range_std_m^2 +
  /// (range_std_fraction x range)^2): a reading's standard deviation, propagated into the
  /// line's covariance. The Polaroid module's +-1 % of reading taken as a 2-sigma
  /// bound, and 2 mm; the detection NEES of the tangent fit was 1.7 on home_like (2 dof) with the
  /// two parts summed (before session 23).
  double rangeStd = 0.002;          ///< range_std_m: constant part of a reading's error.
  double rangeStdFraction = 0.005;  ///< range_std_fraction: part proportional to range.
  /// residual_chi2_probability: a tangent or hybrid fit whose readings disagree with the
  /// perpendicular-echo model more than this quantile of chi-square (1 dof for three readings)
  /// allows, under the range noise above, is no wall (e.g. a stray or crosstalk reading within
  /// the similarity tolerance): no line. 1 turns the test off; the centreline fit is not
  /// tested (its residuals are the model's own error).
  double residualChi2Probability = 0.99;
  /// reject_unresolved_normal: a triplet line whose fitted direction has a standard deviation
  /// above its normal tolerance (max_normal_deviation_deg, or its auto value) is no line. The
  /// normal test asks whether the wall's normal is one all three beams hear specularly; a fit
  /// whose direction error exceeds the tolerance passes it by noise alone, and so does any
  /// compact reflector all three sonars hear: a corner or edge gives three ranges that a
  /// tangent line fits to within millimetres (the circles' curvature over the 0.1 m baseline,
  /// far below the range noise), its "normal" along the reflector's bearing. On the Pioneer's
  /// front ring (0.1 m across a triplet) the direction error grows with range, 4-5 degrees at
  /// 0.8 m and 8-17 degrees at 2-4 m, where the only three-sonar echoes of pioneer_office are
  /// the block's door-frame corners (seeds 1-20: 181 such lines, all false). Off by default:
  /// on a 16-ring (0.15 m across a triplet, rooms of several metres) the lines it removes are
  /// walls (home_like seeds 1-3: 31 % of the lines, line precision 0.983 -> 0.982) and the EKF
  /// loses (seeds 1-10, default.ini: home_like 2.9 -> 3.1 mm, poles 3.0 -> 4.7 mm); off in
  /// config/pioneer_p3dx.ini too, where it removes only false lines but the EKF does not gain
  /// (measurements there).
  bool rejectUnresolvedNormal = false;

  void loadFromConfigFile(const mrpt::config::CConfigFileBase& config,
                          const std::string& section) override;
  void saveToConfigFile(mrpt::config::CConfigFileBase& config,
                        const std::string& section) const override;
};

/// Finds walls in one ring scan: every adjacent triplet (by heading) with similar ranges and
/// its middle reading shortest gives a line, fitted by the centreline or the tangent model,
/// with endpoints at the transducers' perpendicular feet on it (or at the middle beam's edges,
/// see LineExtent).
class LineDetector
{
 public:
  explicit LineDetector(const LineDetectorOptions& options);

  /// The line features of `scan` (a ring that fired at once), in the robot frame. A scan that
  /// lists part of its ring (SonarScan::listed: a driver publishing each ping) gives a line
  /// only from a triplet whose middle sonar it lists, as the timed detect() below takes only
  /// a fresh middle reading: the unlisted values are earlier pings, whose lines were given
  /// when they were new.
  std::vector<LineFeature> detect(const SonarScan& scan) const;

  /// The line features of a step of a timed ring: each triplet's readings are placed where
  /// their transducers were when they fired (`readings.latest`, in the robot frame of
  /// `odometry`), and a triplet gives a line only when its middle reading is fresh, so that
  /// one reading makes at most one line even when the driver repeats it.
  std::vector<LineFeature> detect(const Pose2& odometry, const SonarScan& scan,
                                  const StepReadings& readings) const;

  /// The line through one similar triplet of a ring that fired at once, or none when the fit
  /// fails or its normal strays from the middle beam.
  std::optional<LineFeature> lineFromTriplet(const SonarRing& ring,
                                             const SimilarTriplet& triplet) const;

  /// The normal tolerance for a triplet (max_normal_deviation_deg, or its auto value); none,
  /// whatever the setting, when the triplet's heading gaps reach the wall lobe (no direction
  /// all three beams hear).
  std::optional<double> normalTolerance(const SonarRing& ring,
                                        const SonarRing::Triplet& triplet) const;

  const LineDetectorOptions& options() const { return options_; }

 private:
  std::optional<LineFeature> fitTriplet(const SonarRing& ring, const SimilarTriplet& triplet,
                                        const Pose2 transducers[3]) const;

  LineDetectorOptions options_;
  ChiSquareQuantiles residualQuantiles_;  ///< At options_.residualChi2Probability.
};

}  // namespace sonarslam::detect
