#pragma once
/// Lines from motion: a wall heard by one sonar over consecutive fresh readings while the
/// robot moves (issue 8; not in the paper).
///
/// The paper's line detector needs three adjacent beams on one wall. On the Pioneer's front
/// ring the corridor walls beside the robot are heard only by the sonars at +-90 degrees (the
/// next ones, at +-50, are 40 degrees away, beyond the wall lobe), so no triplet ever faces
/// them. A single sonar moving along a wall hears the foot of the perpendicular from each of
/// its positions: the wall is the common tangent of those range circles, placed with the
/// odometry between the readings. The same tangent fit as the triplet detector's
/// (fitLineTangentToCircles) gives it, with a covariance from the range noise and the
/// odometry's error over the run, and a residual chi-square test rejects runs no single wall
/// explains (a corner, a door recess, a person walking by).

#include <sonarslam/core/angle.h>
#include <sonarslam/core/pose.h>
#include <sonarslam/core/sonar_readings.h>
#include <sonarslam/detect/chi_square_quantiles.h>
#include <sonarslam/detect/features.h>

#include <mrpt/config/CLoadableOptions.h>

#include <string>
#include <vector>

namespace sonarslam::detect
{
/// INI section [motion_lines]; defaults equal config/default.ini.
struct MotionLineOptions : public mrpt::config::CLoadableOptions
{
  bool enabled = true;        ///< enabled
  int minReadings = 4;        ///< min_readings: fresh readings of one sonar in a run.
  double minTravel = 0.6;     ///< min_travel_m: the transducer's travel over the run.
  double maxTravel = 1.5;     ///< max_travel_m: longer runs drop their oldest readings.
  /// max_range_jump_m: consecutive ranges further apart than this plus the transducer's
  /// travel between them belong to different surfaces (a door recess, a corner): a new run.
  double maxRangeJump = 0.05;
  double rangeStd = 0.002;          ///< range_std_m: constant part of a reading's error.
  double rangeStdFraction = 0.005;  ///< range_std_fraction: part proportional to range.
  /// odometry_std_per_m: the odometry's error perpendicular to the wall per metre travelled,
  /// added to each reading's standard deviation by its travel to the run's newest reading
  /// (heading error x lever arm, and lateral slip).
  double odometryStdPerM = 0.01;
  /// correlated_odometry: the odometry's error places the run's older readings together, not
  /// each on its own: a heading error of the run turns every reading about the newest by the
  /// same angle, so reading k is off by about odometryStdPerM x its travel s_k, fully
  /// correlated. The fit still weights each reading by range + odometry variance; with this
  /// on, its covariance is the sandwich P J^T W C W J P with C = diag(range variances) +
  /// odometryStdPerM^2 s s^T (the correlated error), instead of P = (J^T W J)^-1, which
  /// treats the odometry errors as independent and lets them average out in the direction.
  /// Measured on pioneer_office seeds 1-10 (tools/line_errors.py on `sonarslam detect`):
  /// motion-line NEES 3.52 with false (rho 1.94, alpha 1.41 of 1), see config/default.ini.
  bool correlatedOdometry = false;
  /// max_alpha_std_deg: a run whose direction is this uncertain is no line (driving straight
  /// at a wall leaves its direction unobservable).
  double maxAlphaStd = degToRad(3.0);
  /// residual_chi2_probability: quantile of chi-square (readings - 2 dof) the run's residuals
  /// may reach; 1 turns the test off.
  double residualChi2Probability = 0.99;
  /// skip_triplet_readings: readings that are part of a triplet line of the same step are not
  /// used again here (the triplet detector has that wall; one reading, one measurement).
  bool skipTripletReadings = true;
  /// drop_off_lobe_start: a run that fits no line but whose oldest readings lie outside the
  /// wall lobe of the line all its readings fit (their beams could not have heard that wall:
  /// the robot was still turning onto it) drops those readings and is fitted again, until it
  /// fits or grows too short. Without it such a run fits nothing until the turn's readings age
  /// out after max_travel_m.
  bool dropOffLobeStart = false;
  /// sensors = auto | all: auto uses only the sonars that belong to no triplet the line
  /// detector can use (the Pioneer's +-90 degree sonars; none of a 16-ring, where three
  /// adjacent beams hear every wall and a second line from the same readings would count them
  /// twice); all uses every sonar. Measured on pioneer_office: the +-50 degree sonars (sides
  /// of the front triplets) added 10 motion lines, mostly false (line precision 0.86 -> 0.89
  /// without them, the EKF unchanged).
  bool allSensors = false;

  void loadFromConfigFile(const mrpt::config::CConfigFileBase& config,
                          const std::string& section) override;
  void saveToConfigFile(mrpt::config::CConfigFileBase& config,
                        const std::string& section) const override;
};

/// Keeps a run of consecutive fresh readings per sonar and turns a run that one wall explains
/// into a line feature. Each reading goes into at most one line: a run that became a line
/// starts afresh.
class MotionLineDetector
{
 public:
  /// `wallLobe`: how far off its axis a transducer hears a specular wall ([line_detector]
  /// wall_lobe_deg); the wall's normal must lie within it for every reading of a run.
  MotionLineDetector(const MotionLineOptions& options, double wallLobe);

  /// The full beam aperture the footprint test uses (the ring's, set by FeatureDetector).
  void setAperture(double aperture) { aperture_ = aperture; }

  /// The lines that the step's fresh readings complete, in the robot frame of `odometry`.
  /// `skip` (by ring index) marks the sensors whose readings are not to be used in this step
  /// (see FeatureDetector: sonars the triplet detector covers, or whose readings made a
  /// triplet line in this step).
  std::vector<LineFeature> process(const Pose2& odometry, const StepReadings& readings,
                                   const std::vector<bool>& skip);

  /// The readings that this step showed to lie on an extended surface: a sonar that heard one
  /// surface without a range jump over more travel than its beam's footprint there
  /// (2 r tan(aperture / 2)) heard a wall, since a point reflector leaves the beam within
  /// that travel. Wall rejection for TBF (improvement 3) on sonars no triplet covers; it
  /// names the run's earlier readings too, when the run first grows past the footprint.
  const std::vector<SonarReading>& wallReadings() const { return wallReadings_; }

  void reset()
  {
    runs_.clear();
    wallReadings_.clear();
  }
  const MotionLineOptions& options() const { return options_; }

 private:
  std::optional<LineFeature> fitRun(const Pose2& odometry,
                                    const std::vector<SonarReading>& run) const;
  /// The run's oldest readings, counted up to the first inside it, whose beams lie outside
  /// the wall lobe of the line tangent to all the run's range circles (0 when none fits).
  std::size_t offLobeStart(const Pose2& odometry, const std::vector<SonarReading>& run) const;
  /// The run is long enough to fit (min_readings, min_travel_m).
  bool fittable(const std::vector<SonarReading>& run) const;
  /// The run's readings in the robot frame of the step: transducer poses, range circles and
  /// each reading's sigma (range noise and odometry over its travel to the newest reading).
  struct RunGeometry
  {
    std::vector<Pose2> transducers;
    std::vector<Point2> centres;
    std::vector<double> radii, sigmas;
  };
  RunGeometry geometryOf(const Pose2& odometry, const std::vector<SonarReading>& run) const;

  MotionLineOptions options_;
  ChiSquareQuantiles residualQuantiles_;  ///< At options_.residualChi2Probability.
  double wallLobe_;
  std::vector<std::vector<SonarReading>> runs_;  ///< By ring index.
  std::vector<bool> runOnWall_;                  ///< By ring index: the run passed the footprint.
  std::vector<SonarReading> wallReadings_;
  double aperture_ = degToRad(22.5);
};

}  // namespace sonarslam::detect
