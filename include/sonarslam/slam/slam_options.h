#pragma once
/// The `[slam]` INI section: data association, update policy, landmark confirmation and the
/// filter's start.

#include <sonarslam/core/enum_names.h>

#include <mrpt/config/CLoadableOptions.h>

#include <optional>
#include <string>

namespace sonarslam::slam
{
/// Where the EKF linearises its models (`[slam] jacobians`).
enum class JacobianPoint
{
  /// The current estimate (the standard EKF).
  Current,
  /// First-estimates Jacobians (Huang, Mourikis and Roumeliotis 2008): each landmark's
  /// Jacobians at its first estimate (its value when it entered the map), the motion model's
  /// at the robot poses' first estimates (their predictions), so that the linearised system
  /// keeps the unobservable directions of the true one (global position and heading) and the
  /// filter gains no information about them.
  FirstEstimates,
  /// The observability-constrained EKF (Huang, Mourikis and Roumeliotis 2010): the motion
  /// model as with first estimates; each measurement's Jacobians at the current estimate, then
  /// changed as little as possible (least squares over the entries of the robot and that
  /// landmark) so that they see no global translation or rotation of the map whose robot is at
  /// this step's prediction and whose landmarks are at their first estimates. Unlike first
  /// estimates it does not linearise at a landmark's first estimate, which on a long corridor
  /// may lie decimetres off (pioneer_office: a wall mapped 0.15-0.36 m off).
  ObservabilityConstrained
};

/// `[slam] jacobians`.
inline constexpr EnumNames<JacobianPoint, 3> kJacobianPointNames{{{"current", JacobianPoint::Current},
                                                                  {"first_estimates", JacobianPoint::FirstEstimates},
                                                                  {"observability_constrained",
                                                                   JacobianPoint::ObservabilityConstrained}}};

/// Where a wall's (rho, alpha) is written about in the EKF's state (`[slam] wall_anchor`).
enum class WallAnchor
{
  /// The filter frame's origin, the robot's start position: the state holds the wall's
  /// (rho, alpha) itself.
  Start,
  /// The robot's position when the wall entered the map: the state holds (rho - n(alpha) . a,
  /// alpha) for that constant anchor a. A first-estimates Jacobian of a wall reading errs by
  /// about the wall's turn since its first estimate times the distance from the anchor to the
  /// transducer along the wall's normal: from the start position that is the wall's distance
  /// from the start (tens of metres in a hall), from the first sighting about the change of
  /// range since then.
  FirstSighting
};

/// `[slam] wall_anchor`.
inline constexpr EnumNames<WallAnchor, 2> kWallAnchorNames{
    {{"start", WallAnchor::Start}, {"first_sighting", WallAnchor::FirstSighting}}};

/// How an observation updates the state (`[slam] update_method`).
enum class UpdateMethod
{
  /// MRPT's scalar-at-a-time kfEKFAlaDavison, O(n^2) per observation.
  Sequential,
  /// MRPT's kfEKFNaive full-gain update, O(n^3).
  Joint
};

/// `[slam] update_method`.
inline constexpr EnumNames<UpdateMethod, 2> kUpdateMethodNames{
    {{"sequential", UpdateMethod::Sequential}, {"joint", UpdateMethod::Joint}}};

/// Full-ring looks a candidate waits with tentative_max_age_steps = auto: the 30 steps of the
/// default on a ring that fires at once and always echoes anew.
constexpr int kAutoTentativeMaxAgeLooks = 30;

/// confirmations = auto: max(2, round(3 q)) for a run whose steps bring, on average, a share q
/// of fresh echoes (detect::StepFeatures::freshEchoShare). A ring that fires at once (q = 1)
/// sees a real landmark again at the next step, so three sightings cost three steps (the
/// paper's list); on a ring whose values are mostly repeats of older pings (q < 5/6: the
/// Pioneer's 0.3, the Udacity log's 0.47) a sighting joins readings taken over 1/q steps of
/// motion (a motion line: >= 4 readings over >= 0.6 m), and two such sightings are the
/// evidence; never 1, so one outlier never enters the map.
int autoConfirmations(double meanFreshEchoShare);

/// What updates a mapped point landmark (`[slam] point_updates`).
enum class PointUpdates
{
  /// The raw fresh sonar readings that hit it, each a range from its transducer's position
  /// at firing time (models::observeRange), each counted once: TBF only detects and
  /// initialises point landmarks.
  Readings,
  /// TBF point features (the paper), each with the detector's covariance inflated by the
  /// landmark's recent updates (point_correlation_travel_m), since consecutive features
  /// share most of the sliding window's arcs.
  Features
};

/// `[slam] point_updates`.
inline constexpr EnumNames<PointUpdates, 2> kPointUpdatesNames{
    {{"readings", PointUpdates::Readings}, {"features", PointUpdates::Features}}};

/// What updates a mapped wall (`[slam] line_updates`).
enum class LineUpdates
{
  /// Line features: triplet lines and motion lines (the paper's, with motion lines added).
  Features,
  /// The raw fresh readings that hit it, each a range from its transducer's position at
  /// firing time (models::observeWallRange), counted once: line features only detect, start
  /// and extend walls and are the smoother's line sightings. A motion line places readings of
  /// earlier steps with the odometry between them, which the filter has already integrated
  /// into the pose, and a line fit carries the range scale error of its readings; a reading
  /// places nothing, and its scale is the state's (initialSigmaRangeScale).
  Readings
};

/// `[slam] line_updates`.
inline constexpr EnumNames<LineUpdates, 2> kLineUpdatesNames{
    {{"features", LineUpdates::Features}, {"readings", LineUpdates::Readings}}};

/// Which wall readings whose foot lies beyond the wall's heard extent (within
/// reading_extent_gap_m) pair with it (`[slam] reading_beyond_extent`).
enum class ReadingBeyondExtent
{
  /// Any of them (the rule before session 26).
  WithinGap,
  /// Only those whose beam does not hold the extent's nearer end: with the end in the beam the
  /// echo may be the end's (a face's convex edge), which reads sqrt(d^2 + e^2) for a foot e
  /// beyond it at distance d, always long and within the gate while e is small, and whose foot
  /// would grow the extent further.
  EndOutOfBeam
};

/// `[slam] reading_beyond_extent`.
inline constexpr EnumNames<ReadingBeyondExtent, 2> kReadingBeyondExtentNames{
    {{"within_gap", ReadingBeyondExtent::WithinGap}, {"end_out_of_beam", ReadingBeyondExtent::EndOutOfBeam}}};

/// The variance a point landmark's reading is gated on (`[slam] point_reading_gate`).
enum class PointReadingGate
{
  /// Its innovation's own: H P H^T, the reading's variance, point_range_std_m's and the
  /// radius fit's, each once. That is the spread one reading's innovation has, however many
  /// readings of the landmark came before it: counting them (point_reading_correlation_travel_m)
  /// weighs the update, so that readings which err alike count as one, and is no reason to
  /// accept a reading farther from its prediction.
  Own,
  /// The update's: the reading's and the model's variance multiplied by that count, so the
  /// gate widens with every reading of a pass (the rule before session 25).
  Counted
};

/// `[slam] point_reading_gate`.
inline constexpr EnumNames<PointReadingGate, 2> kPointReadingGateNames{
    {{"own", PointReadingGate::Own}, {"counted", PointReadingGate::Counted}}};

/// What a point landmark is (`[slam] point_model`).
enum class PointModel
{
  /// A cylinder of estimated radius r >= 0 (a pole, a table leg, a column): the state holds
  /// its centre, a point feature measures the surface point facing the robot
  /// (models::observeCylinderPoint), a reading the range to the surface. r is kept beside the
  /// state, fitted to the landmark's sightings (slam/cylinder_fit.h).
  Cylinder,
  /// A point (r = 0): the feature is taken as the landmark itself (the paper).
  Point
};

/// `[slam] point_model`.
inline constexpr EnumNames<PointModel, 2> kPointModelNames{
    {{"cylinder", PointModel::Cylinder}, {"point", PointModel::Point}}};

/// Every threshold of the EKF-SLAM front end. Defaults equal the `[slam]` block of
/// config/default.ini.
struct SlamOptions : public mrpt::config::CLoadableOptions
{
  bool usePoints = true;  ///< use_points: feed point features to the filter (ablation switch).
  bool useLines = true;   ///< use_lines: feed line features to the filter (ablation switch).

  /// max_point_updates_per_step / max_line_updates_per_step: the paper updates with at most
  /// one point and one line per step; the most informative associated ones (smallest
  /// innovation covariance) are used.
  int maxPointUpdatesPerStep = 1;
  int maxLineUpdatesPerStep = 1;

  /// point_updates = readings | features (PointUpdates). With readings, a fresh reading updates
  /// the point landmark it hits: the landmark lies inside the beam's cone (aperture/2 of its
  /// axis), within the ring's range limits (a range at the maximum is no echo), it is the
  /// nearest landmark there (no mapped wall in the cone is nearer: a landmark behind a nearer
  /// one is not hit), the range passes the individual gate (1 dof) against it and against no
  /// other point landmark in the cone (ambiguous: no update), and the step's pairings pass the
  /// joint gate together; readings of the sonars of a line feature that updated a wall this
  /// step are the wall's. max_point_updates_per_step and point_update_interval_steps then
  /// only shape the point-feature associations recorded for the smoother; readings are not
  /// limited per step (each is an independent measurement).
  PointUpdates pointUpdates = PointUpdates::Readings;
  /// line_updates = features | readings (LineUpdates). With readings, a fresh reading
  /// updates the mapped wall it hits: the wall's normal through the transducer lies within
  /// the wall lobe of the beam's axis, the foot of that normal within line_extent_gap_m of
  /// the wall's seen extent, the wall is nearer than any other mapped wall or point landmark
  /// the beam reaches, the range passes the individual gate (1 dof) against it and against
  /// nothing else there, and the step's pairings pass the joint gate together (with the
  /// point readings, if point_updates = readings). The foot grows the wall's seen extent.
  /// max_line_updates_per_step then only shapes the line associations recorded for the
  /// smoother.
  LineUpdates lineUpdates = LineUpdates::Readings;
  /// wall_range_std_m: added in quadrature to a reading's own sigma for a wall (what the
  /// straight-wall model leaves out: an uneven surface).
  double wallRangeStdM = 0.0;
  /// wall_opening_depth_m / wall_opening_margin_m (line_updates = readings): openings in a
  /// mapped wall. A reading of the wall that fails the gate, long by at least
  /// wall_opening_depth_m, with the wall's normal inside the beam's cone (a face there would be
  /// heard for sure, unlike at the wall lobe's edge), came from behind the face (a door recess,
  /// an open door, past the wall's end): its beam's footprint on the wall is an opening. A
  /// later reading whose foot lies beyond the wall's seen extent and whose footprint comes
  /// within wall_opening_margin_m of an opening does not update the wall: its first echo may
  /// be the opening's far edge or jamb, not the face. pioneer_office's framed doors have jambs
  /// 6 cm wide 4 cm proud of the wall; the edges are heard across the footprint, so after the
  /// recess the far jamb gave readings 1.4-4 cm short that passed the gate (about 1 cm sigma),
  /// moved the robot 2-3 cm and turned the heading about 0.5 degrees, after which both walls'
  /// readings failed the gate for the rest of the stretch (north corridor, where both walls
  /// have a door at the same place; seed 5 steps 1239-1249). Readings inside the seen extent
  /// are not held (a wall seen again on a later lap). wall_opening_depth_m = 0 (the default)
  /// turns it off; config/pioneer_p3dx.ini sets 0.06 (the figures are in both INI files).
  double wallOpeningDepthM = 0.0;
  double wallOpeningMarginM = 0.15;
  /// point_model = cylinder | point (PointModel). With cylinder, each point landmark's radius
  /// is the least-squares fit of (centre, r) to its paired sightings (the world surface point
  /// and the robot position of each), used once the sightings' view directions span
  /// cylinder_min_span_deg (from one direction the radius and the centre are confounded),
  /// clamped to [0, cylinder_max_radius_m]. Until then, cylinder_radius_prior_std_m is the
  /// radius's standard deviation in association and update: the surface point seen moves by
  /// r (u - u_bar) as the view direction u turns away from the sightings' mean u_bar.
  PointModel pointModel = PointModel::Cylinder;
  double cylinderRadiusPriorStdM = 0.1;
  /// cylinder_view_lag_m: a point feature of a cylinder is the surface point facing this far
  /// behind the robot (robot frame (-lag, 0)): TBF intersects the current arc with arcs of
  /// the last [tbf] window_size x min_displacement_m of travel, so what it finds faces a point
  /// the robot has passed (models::observeCylinderPoint).
  double cylinderViewLagM = 0.15;
  double cylinderMinSpanDeg = 30.0;
  double cylinderMaxRadiusM = 0.5;
  /// cylinder_readings_max_sigma_m (point_updates = readings): the readings' radius fit is
  /// used once its radius's standard deviation is at most this, besides the span above. The
  /// filter takes that radius as exact (its information is the readings' own), so a fit whose
  /// span is reached while its sigma is still the prior's would move the centre by its radius
  /// and mislead every reading from a new direction (office seed 2: a box corner fitted as r =
  /// 72 +- 75 mm over 69 degrees drove the heading 1 degree off, EKF ATE 35 mm). A quarter of
  /// the prior's: the fit holds 16 times its information.
  double cylinderReadingsMaxSigmaM = 0.025;
  /// cylinder_fit_travel_m: the radius is fitted to the sightings of the last this many metres
  /// of travel (0: all of them, at most 64): sightings from two passes disagree by the drift
  /// between them, which a fit over both takes for radius (hall seed 11: radii up to 0.43 m for
  /// pillars of 0.1 m and EKF ATE 1.24 m with all, 0.12 m and 0.29 m with 5 m).
  double cylinderFitTravelM = 5.0;
  /// point_range_std_m: added (in quadrature) to each reading's own standard deviation for a
  /// point landmark: what the point model leaves out (a box corner is no cylinder, a chair leg
  /// stands among others). 2 mm: what `sonarslam calibrate --reference smoother` measures on
  /// home_like seed 1 (2.1 mm; 0 on poles' and column's lone cylinders).
  double pointRangeStdM = 0.002;
  /// point_reading_correlation_travel_m (point_updates = readings): each point reading's
  /// variance (its own and point_range_std_m) is multiplied by the number of that landmark's
  /// reading updates within this much travel, this one included, as point_correlation_travel_m
  /// does for point features. A landmark's readings from nearby viewpoints err alike beyond
  /// their white noise (its estimate's error, the reflector's shape), which counted
  /// independently makes the filter overconfident (poles seeds 1-10: robot NEES worst 29.7
  /// without, 4.8 at 0.5 m). 0 = off. docs/ekf-slam.md "A scenario nobody tunes on: office" (session 21).
  double pointReadingCorrelationTravelM = 0.5;
  /// point_reading_gate (point_updates = readings): the variance a reading's 1-dof gate
  /// (reading_chi2_probability) takes, its innovation's own or the update's counted one
  /// (PointReadingGate). Own: home_like points only (lines off), seeds 1-6, EKF ATE median
  /// 9.4 -> 3.6 mm (a box corner fitted as a 0.13 m cylinder took readings up to 8 of their own
  /// sigmas short through a gate 5-7x as wide, and turned the robot by 1 degree); config/default.ini
  /// has the figures of every scenario.
  PointReadingGate pointReadingGate = PointReadingGate::Own;
  /// point_readings_max_radius_m (point_updates = readings): a cylinder whose trusted radius
  /// exceeds this is updated by its point features instead of its readings (with the
  /// features' radius noise). Its readings would take the radius fit as exact: over hundreds of
  /// readings from one side an error of it moves the centre along the view, and seen from
  /// another side the filter turns the robot to explain it (office's 0.2 m column: 0.75 of a
  /// 1.85 degree heading error on seed 6). 0 = no limit.
  double pointReadingsMaxRadiusM = 0.1;

  /// point_covariance_scale / line_covariance_scale: the filter uses scale x the detector's
  /// covariance of each feature, to calibrate the detectors' noise models against the
  /// innovations they actually produce (1 = trust them as they are).
  double pointCovarianceScale = 1.0;
  double lineCovarianceScale = 1.0;

  /// point_update_interval_steps: a point landmark updates the filter at most once in this
  /// many steps. TBF features of consecutive steps reuse most of the sliding window's arcs, so
  /// their errors are strongly correlated; the EKF treats every update as independent and
  /// counting the same arcs again and again makes it overconfident (1 = every step).
  int pointUpdateIntervalSteps = 1;

  /// point_update_travel_m: a point landmark updates the filter at most once in this much
  /// robot travel (0 = no limit). Features this far apart share no sliding-window arcs (the
  /// window spans window_size x min_displacement_m of travel), so each update is one
  /// independent measurement at its own covariance, where point_correlation_travel_m weighs
  /// down every feature of a correlated run instead; a robot turning in place or standing
  /// adds no travel and so no update of the same arcs. The sightings between updates are
  /// recorded for the smoother (associations.csv), weighed by point_correlation_travel_m.
  double pointUpdateTravelM = 0.0;

  /// point_correlation_travel_m: the errors of one landmark's TBF features are correlated
  /// over this much robot travel. They share arcs of the sliding window (it spans window_size
  /// x min_displacement_m = 0.5 m by default), and a pole answers from its surface point facing
  /// the robot, which moves round the pole only as the view changes. Measured on home_like
  /// (table legs, errors against their centres): correlation 0.55-0.6 within 0.5 m of travel,
  /// 0.18 at 0.5-1 m, none or negative beyond. Each point update therefore uses the
  /// detector's covariance times the number of that landmark's updates within this travel
  /// (itself included): together they count about as one independent sighting. 0 = every
  /// update independent.
  double pointCorrelationTravelM = 1.0;
  /// line_correlation_travel_m: the same for line landmarks (the mechanism is one, see
  /// point_correlation_travel_m): each line update uses the detector's covariance times the
  /// number of that landmark's line updates within this travel, itself included. 0 = every
  /// line update independent.
  double lineCorrelationTravelM = 0.5;

  /// individual_chi2_probability: a measurement may pair with a landmark when its squared
  /// Mahalanobis distance is below the chi-square quantile of this probability (2 dof).
  double individualChi2Probability = 0.95;
  /// reading_chi2_probability: a raw range reading of a wall (line_updates = readings) may pair
  /// with the wall its beam reaches when its squared Mahalanobis distance is below the
  /// chi-square quantile of this probability (1 dof; a point landmark's reading by
  /// point_reading_chi2_probability's), and a step's m paired readings are jointly compatible
  /// below its quantile with m dof. Apart from
  /// individual_chi2_probability / joint_chi2_probability (the features' JCBB gates, 2 dof per
  /// pairing) because the two are chosen on different grounds: a gate of 2 sigma (0.95) keeps
  /// every recorded reading innovation inside 2 sigma, while the features' gates at 0.99 make
  /// the features' association worse (config/default.ini has the figures).
  double readingChi2Probability = 0.99;
  /// point_reading_chi2_probability: the same 1-dof gate for a reading of a point landmark
  /// (point_updates = readings), apart because a cone holds more reflectors than the mapped
  /// point (chair legs among others, a box's corners), and an echo from one beside it is nearer
  /// its prediction than a wall's stray echo is to a wall's. Session 25 raised the walls' gate
  /// to 0.99 (poles and column RPE, config/default.ini) and kept the points' at 0.95, which
  /// 0.99 does not improve anywhere it was tuned.
  double pointReadingChi2Probability = 0.95;
  /// reading_huber_sigmas: a paired reading whose innovation exceeds this many of its
  /// predicted sigmas updates with its innovation variance S scaled by |nu| / (k sqrt(S))
  /// (Huber's weight, as one iteration of reweighted least squares), so that a spurious echo
  /// that passes the gate (a simulated ghost, crosstalk, a person) moves the state by at most
  /// k sigma's worth. 0 = off. Measured in docs/ekf-slam.md "Walls written about where they were heard"
  /// (session 18: the hall's ghost echoes under a consistent filter).
  double readingHuberSigmas = 1.0;
  /// max_pairing_sigma_m: a sighting whose predicted innovation sigma exceeds this (metres; a
  /// reading's range, a point feature's largest axis, a line feature's rho) updates nothing
  /// unless the local-map match (local_match) accepted it with others. Where the filter is this
  /// unsure of a surface, one echo, or one point seen where a mapped one might be, says little
  /// about which surface it came from; a wrong one closes a loop metres off. 0 = off. Needed
  /// by a filter whose covariance grows honestly (jacobians = observability_constrained):
  /// pioneer_office seeds 1-20 with it off, 7 of the 20 runs diverged at their loop closure.
  double maxPairingSigmaM = 0.0;
  /// right_angle_sigma_deg: a structural prior for buildings whose walls meet at right angles
  /// (corridors, offices). Each wall landmark, once its seen extent reaches
  /// right_angle_min_length_m, is constrained once to meet the map's first such wall (the
  /// reference) at a multiple of 90 degrees, a measurement of alpha - alpha_ref - k 90 deg = 0
  /// with this sigma, when its estimate is within right_angle_tolerance_deg of square and
  /// passes the right_angle_chi2_probability gate (both walls' covariance plus sigma^2). A wall
  /// farther off square is left alone. It ties the corridors of a loop across the Pioneer's turns in place,
  /// where no landmark seen before a turn fixes the heading after it. 0 = off. A wall of a map
  /// given with --map (not frozen) counts as not yet constrained: map.json does not record it.
  /// 0.2 in both configuration files (config/default.ini has the figures).
  double rightAngleSigmaDeg = 0.2;
  double rightAngleToleranceDeg = 3.0;
  double rightAngleMinLengthM = 2.0;
  /// right_angle_chi2_probability: the 1-dof gate of the right-angle prior and of a slab's
  /// parallel faces (1 = no gate: the tolerance alone decides). The tolerance says which walls
  /// are square; the gate refuses a square wall whose direction the filter is surer of than it
  /// should be (a wall started while the robot's heading was off by more than its sigma), and
  /// refused, the wall keeps that error and the robot with it. At 0.99, pioneer_office seed 56:
  /// the north corridor's two walls 1.9 degrees off square at 0.70 degrees sigma (2.6-2.7
  /// sigma, the gate 2.58) were refused from step 1060 on, the robot's heading stayed 2 degrees
  /// off and the run ended 0.27 m off (0.025 m at 0.999). Figures in config/default.ini.
  double rightAngleChi2Probability = 0.999;
  /// slab_max_thickness_m: a structural prior for walls heard from both sides (a partition).
  /// A face is heard from its own side only (LandmarkInfo::facing), so a slab's two faces are
  /// two walls, and the second, started where only the first is known, inherits the robot's
  /// error then. Each wall landmark, once its seen extent reaches right_angle_min_length_m, is
  /// constrained once to lie slab_thickness_m (sigma slab_thickness_std_m) behind a wall that
  /// faces the other way, overlaps it along the line, runs within right_angle_tolerance_deg of
  /// antiparallel and lies behind it by at most this (the nearest such), when the measurement
  /// passes the 99 % chi-square gate. Furniture deeper than this (desks) is left alone. It
  /// involves no robot state. 0 = off.
  double slabMaxThicknessM = 0.4;
  double slabThicknessM = 0.2;
  double slabThicknessStdM = 0.1;
  /// joint_chi2_probability: a set of k pairings is jointly compatible when its joint squared
  /// Mahalanobis distance is below the quantile of this probability with 2k dof.
  double jointChi2Probability = 0.95;
  /// new_landmark_chi2_probability: a measurement individually compatible with some map
  /// landmark at this (looser) level is ambiguous, so it never starts a new landmark.
  double newLandmarkChi2Probability = 0.999;

  /// line_extent_gap_m: an observed wall segment may pair with a map line only when the two
  /// segments overlap along the line or leave a gap of at most this. A line's extent is only
  /// where its wall was heard (the detectors' segments are the readings' feet), so a wall seen
  /// in pieces, between poles or door openings, leaves gaps: 1 m keeps such pieces one line
  /// (poles seeds 1-10: EKF ATE median 14.6 -> 10.6 mm against 0.5 m, 9 -> 7 lines;
  /// docs/ekf-slam.md "Line extents"); 2 m carries a wall across furniture standing in front of it
  /// (config/default.ini has the figures).
  double lineExtentGapM = 2.0;
  /// reading_extent_gap_m (line_updates = readings): a wall reading belongs to a map line only
  /// when its foot on the line lies within this of the line's heard extent; no value (`auto`)
  /// takes line_extent_gap_m. Farther beyond, the reading is as likely another surface's (a
  /// corner's other wall, a wall not mapped yet), and the wall then competes for it with the
  /// landmark it belongs to.
  std::optional<double> readingExtentGapM = 1.0;
  /// reading_beyond_extent (line_updates = readings): which readings with a foot beyond the
  /// heard extent pair (ReadingBeyondExtent). EndOutOfBeam: office walls only (use_points =
  /// false), never tuned on, EKF ATE median seeds 1-10 / 11-20 32.5 / 28.2 -> 15.1 / 12.1 mm;
  /// config/default.ini has the rest of the figures.
  ReadingBeyondExtent readingBeyondExtent = ReadingBeyondExtent::EndOutOfBeam;

  /// confirmations: observations (the first included) a tentative landmark needs before it
  /// enters the map; auto (the default): autoConfirmations() of the run's mean fresh-echo
  /// share (3 on a ring that fires at once and always echoes anew, 2 on a sparse or
  /// repeating ring).
  std::optional<int> confirmations;
  /// tentative_max_age_steps: a tentative landmark not seen again for this many steps is
  /// dropped; auto (the default): for 30 full-ring looks, each step counting as its share of
  /// fresh echoes (detect::StepFeatures::freshEchoShare): 30 steps on a ring that fires at
  /// once, about 90 on one whose values are a third fresh.
  std::optional<int> tentativeMaxAgeSteps;
  /// tentative_point_gate_m: a point observation confirms a tentative point this close to it.
  double tentativePointGateM = 0.15;
  /// tentative_line_rho_gate_m / tentative_line_alpha_gate_deg: gates for confirming a tentative line.
  double tentativeLineRhoGateM = 0.10;
  double tentativeLineAlphaGateDeg = 5.0;
  /// retrace_line_rho_gate_m / retrace_line_alpha_gate_deg: an unpaired wall piece that
  /// overlaps a map line's extent (within line_extent_gap_m) and lies this close to it in
  /// offset and angle starts no new line: it is that wall seen while the estimate had drifted
  /// past the association gate (faces of furniture in front of a wall are farther apart,
  /// e.g. 0.9 m for home_like's sofa).
  double retraceLineRhoGateM = 0.25;
  double retraceLineAlphaGateDeg = 10.0;
  /// retrace_ambiguous_lines: the retrace test also takes the unpaired wall pieces that are
  /// ambiguous (individually compatible with a map landmark at the new-landmark gate, so they
  /// start nothing): a piece that retraces a map line grows that line's extent. Without it such
  /// a piece is dropped, the line's extent stops where the last paired piece ended, and the next
  /// piece of the same wall, beyond line_extent_gap_m of it, starts a duplicate (pioneer_office:
  /// a corridor wall mapped as 2-5 lines; docs/real-rings.md "Real sonar rings").
  bool retraceAmbiguousLines = false;
  /// join_new_wall_pieces: two unpaired wall pieces of one step that confirm on the same wall
  /// (the retrace gates and line_extent_gap_m between them: a triplet line and a motion line,
  /// each confirming its own tentative candidate) start one landmark, the second growing its
  /// extent. Without it they start two, which the duplicate merge never joins (landmarks seen
  /// in the same step are kept apart).
  bool joinNewWallPieces = true;

  /// local_match: before unpaired measurements may start landmarks, match the step's
  /// measurements together with the tentative candidates of the last steps (the local map,
  /// each at the robot's current estimate) jointly against the group of mapped landmarks
  /// within local_match_radius_m (JCBB with the full covariance), when the robot's position
  /// uncertainty exceeds local_match_trigger_sigma_m or a mapped landmark of that group was
  /// last seen local_match_revisit_travel_m of travel ago or more (a return to mapped parts).
  /// The gates add local_match_sigma_xy_m and local_match_sigma_theta_deg to the robot's
  /// covariance: the drift a filter that has run long without correction has and its
  /// covariance does not show (an overconfident filter fails exactly where a return must be
  /// recognised). The match is accepted when it pairs at least local_match_min_pairings and
  /// more than the step's own association; its pairings then update the filter (with the
  /// filter's own covariance, every pairing, not only one point and one line), and the
  /// candidates it paired leave the tentative list instead of becoming duplicates.
  bool localMatch = true;
  double localMatchRadiusM = 5.0;
  double localMatchTriggerSigmaM = 1.0;
  double localMatchRevisitTravelM = 10.0;
  double localMatchSigmaXyM = 0.3;
  double localMatchSigmaThetaDeg = 5.0;
  int localMatchMinPairings = 1;
  /// local_match_requires_return: a match tried for a return (not for the position sigma or a
  /// lost wall) is accepted only when it pairs, other than the step's own association did, a
  /// landmark last seen local_match_revisit_travel_m of travel ago or more: the drift the
  /// widened gate stands for is the drift since then. Without it any unpaired sighting near a
  /// landmark seen a moment ago could be forced in by the widened gate whenever some other
  /// landmark of the group is an old one (in a room, nearly always).
  bool localMatchRequiresReturn = true;
  /// local_match_gates_wall_readings: with line_updates = readings a line pairing of an
  /// accepted match updates nothing itself (the wall's readings do), so the step's readings of
  /// a wall the match recognised are gated (1 dof and jointly) with the robot's covariance
  /// widened as the match was accepted under; the update uses the filter's own covariance.
  /// Without it the readings that carry the recognition fail the unwidened gate.
  bool localMatchGatesWallReadings = false;
  /// local_match_lifts_refusal_hold (with local_match_gates_wall_readings): a wall reading
  /// that follows a refused one of the same transducer over the same stretch is held (the
  /// wall there may not be the mapped plane, see wall_opening_depth_m), except when its foot
  /// lies beyond the wall's seen extent (the robot driving along the wall, reading it there for
  /// the first time) on a step whose accepted local-map match recognised the wall: then the
  /// refusal says the pose had drifted beyond the unwidened gate, not that the wall is not
  /// there (inside the seen extent the hold stays: lifted there too, pioneer_office seeds
  /// 21-60's EKF ATE median went 0.1490 -> 0.1495 m, 8 seeds 0.9-5.1 mm worse, against 3
  /// seeds changing by more than 0.5 mm with the extent's condition). Without it a robot
  /// whose pose drifts past both corridor walls' gates never takes them again: every reading
  /// the match's widened gate lets through follows a refused one (pioneer_office's west
  /// corridor across the block's framed door, the outer wall's recess just before it: seed 50
  /// from step 1597, both walls 3-8 cm off for the rest of the corridor). Openings still hold
  /// their readings. Off by default (inert without local_match_gates_wall_readings);
  /// config/pioneer_p3dx.ini sets it (figures there).
  bool localMatchLiftsRefusalHold = false;
  /// local_match_lost_wall_travel_m (line_updates = readings; 0 = off): the local match is also
  /// tried when a wall of the local group has lost the robot. Its readings failed the 1-dof
  /// gate but each fitted the robot's covariance widened as a match widens it, over at least
  /// this much travel; no two of those readings were more than half of it apart, the last was
  /// at most half of it ago, and none of the wall's readings updated it since the first. The
  /// robot is still driving along the wall and its pose has drifted past the gate. No return
  /// (local_match_revisit_travel_m) or position sigma (local_match_trigger_sigma_m) shows that.
  /// With local_match_gates_wall_readings the match's recognition lets the wall's readings back
  /// in. A wall read through a wall not yet mapped fails even the widened gate, and a wall left
  /// behind stops being read, so neither counts. pioneer_office's north corridor (seeds 21, 38):
  /// both walls have a door at the same place. Past it, the readings of both walls failed the
  /// gate for the rest of the stretch (innovations of 3-10 cm against about 1 cm sigma: 1.4-1.8
  /// degrees of heading error from the odometry across the doors' 1.2 m without updates). Figures
  /// in config/pioneer_p3dx.ini.
  double localMatchLostWallTravelM = 0.0;
  /// lost_walls_sigma_xy_m, lost_walls_sigma_theta_deg (with local_match_lost_wall_travel_m;
  /// 0 = off): when at least local_match_min_pairings walls of the local group have lost the
  /// robot at once (both walls of a corridor), the drift their readings show is the robot's,
  /// and its covariance grows by these sigmas (x and y, heading) before the step's readings are
  /// gated, as process noise the odometry model did not have. The walls' readings then pass
  /// their own gate and correct the pose; the walls are no longer lost, so the growth comes at
  /// most once per local_match_lost_wall_travel_m of travel. The local match the lost walls also
  /// trigger needs line or point features to pair, which the walls beside a robot in a corridor
  /// rarely give (pioneer_office seed 93, from step 740: both walls refused for 6 m of travel,
  /// the heading 4 degrees off at 1.1 degrees sigma, the run 0.52 m off; with 0.075 m and 1.25
  /// degrees 0.039 m). Figures in config/pioneer_p3dx.ini.
  double lostWallsSigmaXyM = 0.0;
  double lostWallsSigmaThetaDeg = 0.0;
  /// local_match_unambiguous_pairings: a match with fewer pairings is accepted only when each
  /// paired measurement is individually compatible (widened gate) with one landmark only.
  int localMatchUnambiguousPairings = 3;
  /// local_match_max_measurements: at most this many (the step's first, then the most recent
  /// candidates) enter the match; local_match_max_nodes bounds the JCBB search.
  int localMatchMaxMeasurements = 10;
  int localMatchMaxNodes = 20000;

  /// merge_duplicates: every merge_check_every_steps steps, two landmarks of one type that
  /// were never paired in the same step and whose difference is compatible with zero at the
  /// merge_chi2_probability gate (2 dof, with the full covariance: both landmarks' blocks and
  /// their cross-covariance) are one landmark mapped twice: the filter applies the constraint
  /// "the two are equal" as a noise-free observation and removes the younger from the state;
  /// merges.csv records it, and its earlier associations count as the survivor's. Lines must
  /// also overlap along the line or leave a gap of at most merge_line_gap_m between their
  /// extents (projected on the older line). Cylinders (point_model = cylinder) are equal when
  /// their surface points facing the thinner one's views are, with the radii's uncertainty as
  /// noise, and the thicker one survives. On by default since session 21 (office, never tuned
  /// on, had its 0.2 m column mapped twice, a centre and a surface point, on 27 of 30 seeds;
  /// config/default.ini has the figures).
  bool mergeDuplicates = true;
  double mergeChi2Probability = 0.99;
  int mergeCheckEverySteps = 10;
  /// merge_line_gap_m: the largest gap along the line between two line landmarks' extents that
  /// the merge still takes for one wall (the pieces either side of a door).
  double mergeLineGapM = 1.0;
  /// final_merge_line_gap_m: with merge_duplicates on and a value above 0, one more merge pass
  /// after the last step (SlamRun::finish) whose line gap is this. Walls the filter had to keep
  /// apart while it ran (merged then, their landmarks turn with the robot's heading error) are
  /// one in the final map and in the smoother's associations; the trajectory is not changed.
  double finalMergeLineGapM = 0.0;

  /// initial_sigma_xy_m / initial_sigma_theta_deg: the start pose's uncertainty (the map frame is
  /// the start pose, so this is small but positive to keep the covariance definite).
  double initialSigmaXyM = 0.001;
  double initialSigmaThetaDeg = 0.05;
  /// initial_sigma_turn_scale: prior standard deviation of the odometry's turn scale error,
  /// which the filter estimates (a wheelbase calibrated to better than about 1 %).
  double initialSigmaTurnScale = 0.01;
  /// initial_turn_scale: the prior's mean of that turn scale error, the filter's first
  /// estimate: 0 (turns taken as calibrated), or what `sonarslam calibrate` measured on another
  /// log of the same robot, with its standard error as initial_sigma_turn_scale.
  double initialTurnScale = 0.0;
  /// initial_sigma_heading_drift: prior standard deviation [rad/m] of the odometry's heading
  /// drift per metre driven, which the filter estimates: unequal wheel radii make a straight
  /// drive a slow curve ((e_right - e_left) / wheelbase for wheel scale errors e). 1e-9 (the
  /// least, the default) holds it at 0; config/pioneer_p3dx.ini estimates it (0.003).
  double initialSigmaHeadingDrift = 1e-9;
  /// initial_sigma_range_scale: prior standard deviation of the sonar's range scale error
  /// (a reading of geometric range d reads d (1 + k); 0.17 % per degree C between the air and
  /// the speed of sound the electronics assume). Only raw readings measure it; 1e-9 (the least) holds it at 0.
  double initialSigmaRangeScale = 0.005;

  /// symmetry_tolerance: largest |P - P^T| relative to the largest |P| before the divergence
  /// guard stops the run.
  double symmetryTolerance = 1e-6;
  /// full_health_check_every_steps: the O(n) divergence checks run every step; the O(n^3)
  /// symmetry and definiteness check of the whole covariance audits a copy taken this often,
  /// its work spread evenly over the steps until the next copy (DivergenceGuard).
  int fullHealthCheckEverySteps = 25;

  /// update_method: sequential or joint (see UpdateMethod). Both give the same result because
  /// each observation is decorrelated before the update (see EkfSlamFilter).
  UpdateMethod updateMethod = UpdateMethod::Sequential;

  /// jacobians: where the observation and motion models are linearised, "current" (the
  /// standard EKF), "first_estimates" (FEJ-EKF) or "observability_constrained" (OC-EKF, see
  /// JacobianPoint). Measured in
  /// docs/ekf-slam.md "Consistency: first-estimates Jacobians".
  JacobianPoint jacobians = JacobianPoint::FirstEstimates;

  /// wall_anchor: the point a wall's (rho, alpha) is written about in the state (see
  /// WallAnchor); maps, records and the smoother see world (rho, alpha) either way.
  WallAnchor wallAnchor = WallAnchor::FirstSighting;

  void loadFromConfigFile(const mrpt::config::CConfigFileBase& source,
                          const std::string& section) override;
  void saveToConfigFile(mrpt::config::CConfigFileBase& target,
                        const std::string& section) const override;
};

}  // namespace sonarslam::slam
