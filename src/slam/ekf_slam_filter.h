#pragma once
/// EKF-SLAM with point and line landmarks on MRPT's Kalman filter framework (paper section IV).
///
/// This header includes MRPT's CKalmanFilterCapable; code that only runs the filter should
/// use SlamRun (slam_run.h), which keeps MRPT out of its includes.

#include <sonarslam/detect/features.h>
#include "slam/cylinder_fit.h"
#include "slam/divergence_guard.h"
#include "slam/jcbb.h"
#include <sonarslam/slam/odometry_noise.h>
#include <sonarslam/slam/slam_options.h>
#include <sonarslam/slam/slam_records.h>
#include "slam/tentative_landmarks.h"

#include <mrpt/bayes/CKalmanFilterCapable.h>

#include <deque>
#include <map>
#include <optional>
#include <vector>

namespace sonarslam::slam
{
/// The EKF: state (x, y, theta) of the robot, the scale error s of the odometry's turns, the
/// scale error k of the sonar's ranges and the odometry's heading drift c per metre, then two
/// parameters per landmark, points as world (x, y) and lines as world (rho, alpha), told apart
/// by a per-landmark type table.
///
/// The odometry's heading error is mostly systematic: a wheelbase that is not the nominal one
/// scales every turn (0.5 % in the simulated home_like, about 1.8 degrees a lap). White
/// increment noise cannot represent an error that repeats at every turn, so the filter
/// estimates it: a turn dtheta reported by the odometry is taken as dtheta (1 + s), with s a
/// constant starting at 0 with sigma initial_sigma_turn_scale. Wheels whose radii differ make
/// every straight drive a slow curve: a P3-DX whose wheels differ by 0.04 % drifts 0.0012 rad
/// per metre, 1.4 degrees along a 20 m corridor, which no turn scale holds (the robot does not
/// turn) and which walls seen along the way cannot hold either when each is mapped after the
/// heading has already drifted. The filter estimates this drift c too: a forward increment dx
/// turns the robot by c dx besides its reported turn. For wheel scale errors e_l, e_r and
/// wheelbase b, c = (e_r - e_l) / b and s takes (e_l + e_r) / 2 and the wheelbase's error: the
/// model is exact to first order for any differential drive (initial_sigma_heading_drift).
///
/// Every range of one run shares one scale error: the electronics turn time of flight into
/// range with an assumed speed of sound, 0.17 % off per degree C of air temperature. A raw
/// reading (point_updates or line_updates = readings) of geometric range d is taken as
/// d (1 + k), with k a constant starting at 0 with sigma initial_sigma_range_scale; thousands
/// of readings with independent noise but one shared scale would otherwise make the filter
/// certain of a map that is too small or too large. Features (TBF points, line fits) are
/// taken as the detectors give them: k does not enter them.
///
/// MRPT's CKalmanFilterCapable<6, 2, 2, 3> has one compile-time landmark size and one
/// observation-noise matrix per iteration, while every feature comes with its own covariance.
/// Each step therefore runs two iterations of the base class:
///  1. prediction from the odometry increment, with no observations;
///  2. after our own JCBB association, an update in which every used observation is
///     transformed by T = V^T L^-1 (z' = T z, h' = T h): L^-1 whitens its own covariance
///     R = L L^T, so that the single noise matrix the base class knows is the identity, and the
///     rotation V makes the two components' innovations uncorrelated (given the observations
///     before it). The second property makes MRPT's scalar-at-a-time update exact: it computes
///     both components' innovations before updating with the first, which is only right when
///     the first update does not move the second component's prediction. New landmarks enter in the same
///     iteration through the six-argument OnInverseObservationModel with their own covariance.
/// Unassociated observations go to a tentative list first and reach the base class only when
/// confirmed, so the base class never adds a landmark we did not ask for. The update is the
/// base class's sequential scalar update (kfEKFAlaDavison, O(n^2) per observation) or, with
/// update_method = joint, its full-gain update (kfEKFNaive, O(n^3)).
///
/// With point_updates = readings (SlamOptions::pointUpdates) the base class's iteration only
/// updates lines and adds landmarks; the point landmarks are then updated with the step's raw
/// readings, a 1-dof range each (models::observeRange): our own sequential scalar EKF update
/// on the same state and covariance (updateWithReadings), the base class having a fixed
/// observation size of 2.
class EkfSlamFilter : public mrpt::bayes::CKalmanFilterCapable<6, 2, 2, 3>
{
 public:
  /// Vehicle part of the state: x, y, theta, turn scale error, range scale error, heading drift.
  static constexpr std::size_t kVehicleSize = 6;
  static constexpr std::size_t kTurnScaleError = 3;   ///< Index of s in the state.
  static constexpr std::size_t kRangeScaleError = 4;  ///< Index of k in the state.
  static constexpr std::size_t kHeadingDrift = 5;     ///< Index of c in the state.

  EkfSlamFilter(const SlamOptions& options, const OdometryNoiseModel& odometryNoise);

  /// Starts (or restarts) with an empty map and the robot at `pose` with the configured
  /// initial uncertainty.
  void start(const Pose2& pose);

  /// Adds a saved map (map frame, e.g. from map.json) to the state after start(): each
  /// landmark with its own covariance, uncorrelated with the robot and with the others. With
  /// `frozen` the map is held fixed (localisation): no landmark is added, moved or grown, and
  /// after every update the landmarks' means and covariances are restored, their correlations
  /// with the robot cleared; the robot's update still sees each landmark's uncertainty in the
  /// innovation covariance (as extra measurement noise). Throws std::invalid_argument for a
  /// non-finite landmark or a covariance that is not symmetric positive definite.
  void addMap(const std::vector<results::Landmark>& map, bool frozen);
  /// Whether the map is frozen (addMap with `frozen`).
  bool mapFrozen() const { return frozen_; }

  /// Predicts with the robot-frame odometry increment (dx, dy, dtheta), associates the step's
  /// features by JCBB, updates with at most the configured number of points and lines and
  /// initialises confirmed tentative landmarks. Throws std::invalid_argument naming the step
  /// for malformed features and DivergenceError when the state stops being a valid Gaussian.
  StepReport processStep(const detect::StepFeatures& features, const Eigen::Vector3d& increment);

  Pose2 robotPose() const;
  /// The estimated scale error s of the odometry's turns (true turn = reported x (1 + s)).
  double turnScaleError() const;
  /// The sonar's range scale error k the filter learned from raw readings (a reading of
  /// geometric range d reads d (1 + k): the speed of sound the electronics assume against the
  /// air's), and its standard deviation.
  double rangeScaleError() const;
  double rangeScaleErrorSigma() const;
  double turnScaleErrorSigma() const;
  /// The odometry's heading drift c [rad/m] the filter learned (a forward increment dx turns
  /// the robot by c dx besides its reported turn), and its standard deviation.
  double headingDrift() const;
  double headingDriftSigma() const;
  Eigen::Matrix3d robotCovariance() const;
  std::size_t landmarkCount() const { return landmarks_.size(); }
  /// How many steps' associations came from an accepted local-map match since start().
  std::size_t localMatches() const { return localMatches_; }
  /// How many times walls that lost the robot together grew its covariance since start().
  std::size_t lostWallGrowths() const { return lostWallGrowths_; }
  std::vector<results::Landmark> landmarks() const;
  const TentativeLandmarks& tentativeLandmarks() const { return tentative_; }

  /// The full state and covariance (read-only views of the base class's storage).
  Eigen::VectorXd stateVector() const;
  StateCovarianceRef stateCovariance() const;

  /// The predicted measurement of landmark `index` at the current state (exposed for tests).
  PredictedMeasurement predictLandmark(std::size_t index) const;

  /// Runs the duplicate merge now (as processStep does every merge_check_every_steps steps),
  /// exposed for tests; returns the merges made.
  std::vector<results::LandmarkMerge> mergeDuplicatesNow() { return mergeDuplicates(options_.mergeLineGapM); }
  /// The merge pass after the last step (SlamOptions::finalMergeLineGapM): none when merges
  /// are off, the map is frozen or the gap is 0; returns the merges made.
  std::vector<results::LandmarkMerge> finalMerges();

 protected:
  // CKalmanFilterCapable's interface.
  void OnGetAction(KFArray_ACT& u) const override;
  void OnTransitionModel(const KFArray_ACT& u, KFArray_VEH& x, bool& skipPrediction) const override;
  void OnTransitionJacobian(KFMatrix_VxV& F) const override;
  void OnTransitionNoise(KFMatrix_VxV& Q) const override;
  void OnPreComputingPredictions(const vector_KFArray_OBS& predictions,
                                 std::vector<size_t>& toPredict) const override;
  void OnGetObservationNoise(KFMatrix_OxO& R) const override;
  void OnGetObservationsAndDataAssociation(vector_KFArray_OBS& z, std::vector<int>& association,
                                           const vector_KFArray_OBS& predictions, const KFMatrix& S,
                                           const std::vector<size_t>& indicesInS,
                                           const KFMatrix_OxO& R) override;
  void OnObservationModel(const std::vector<size_t>& indices,
                          vector_KFArray_OBS& predictions) const override;
  void OnObservationJacobians(size_t index, KFMatrix_OxV& Hx, KFMatrix_OxF& Hy) const override;
  void OnSubstractObservationVectors(KFArray_OBS& a, const KFArray_OBS& b) const override;
  void OnInverseObservationModel(const KFArray_OBS& z, KFArray_FEAT& yn, KFMatrix_FxV& dyn_dxv,
                                 KFMatrix_FxO& dyn_dhn, KFMatrix_FxF& dyn_dhn_R_dyn_dhnT,
                                 bool& useJacobian) const override;
  void OnNewLandmarkAddedToMap(size_t observationIndex, size_t landmarkIndex) override;
  void OnNormalizeStateVector() override;

 private:
  /// Book-keeping the state vector does not hold.
  struct LandmarkInfo
  {
    results::LandmarkType type = results::LandmarkType::Point;
    Segment extent;  ///< Lines only, world frame.
    /// Lines only, world frame: the unit normal pointing to the side the wall was first seen
    /// from (a face is heard from its own side only: a desk's north face is not what a beam
    /// from south of the desk hears). Zero when unknown (a saved map's wall without one):
    /// either side.
    Vector2 facing = Vector2::Zero();
    int observations = 0;
    /// The id in records and map.json: the order of creation, kept when an older landmark
    /// leaves the state in a merge (so ids are indices until the first merge).
    int id = 0;
    /// Steps in which it was paired or initialised (ascending): two landmarks seen in one
    /// step are two things, never a duplicate.
    std::vector<std::size_t> seenSteps;
    double lastSeenTravel = 0;  ///< travel_ when it was last paired or initialised.
    std::optional<std::size_t> lastUpdateStep;
    std::optional<double> lastUpdateTravel;  ///< travel_ at lastUpdateStep.
    /// The robot's travel at each update within the last correlationTravel(type) metres.
    std::deque<double> recentUpdateTravel;
    /// Points with point_updates = readings: the robot's travel at each reading update within
    /// the last point_reading_correlation_travel_m metres.
    std::deque<double> recentReadingTravel;
    /// The parameters the landmark entered the map with, as the state holds them (about
    /// `anchor`): its linearisation point with jacobians = first_estimates.
    Vector2 firstEstimate = Vector2::Zero();
    /// Lines only, filter frame: the constant point the state writes the wall about
    /// ([slam] wall_anchor): the state holds (rho - n(alpha) . anchor, alpha) for the wall
    /// (rho, alpha) of the filter's frame. Zero for points and with wall_anchor = start.
    Vector2 anchor = Vector2::Zero();
    /// Points with point_model = cylinder: the radius (0 until a fit is trusted) and its
    /// standard deviation, and the sightings it is fitted to (SlamOptions::pointModel).
    double radius = 0;
    double radiusSigma = 0;
    std::vector<CylinderView> views;
    double viewVarianceSum = 0;  ///< Of the sightings' measurement noise (per axis).
    Vector2 meanViewDirection = Vector2::Zero();  ///< Of the sightings, at the last fit.
    bool radiusTrusted = false;  ///< A fit was trusted (CylinderFit::trusted) at least once.
    /// Walls with line_updates = readings: per transducer (ring index), the stretch of this
    /// wall its latest reading's beam covered, when that reading failed the gate against the
    /// wall; cleared by the transducer's next reading of the wall (see updateWithReadings).
    std::vector<std::pair<std::size_t, Segment>> refusedBeams;
    /// Walls with line_updates = readings: the footprints of the readings that were long by
    /// wall_opening_depth_m or more (their echo came from behind the face: an opening, see
    /// SlamOptions::wallOpeningDepthM), world frame, overlapping ones joined.
    std::vector<Segment> openings;
    /// Walls with line_updates = readings (SlamOptions::localMatchLostWallTravelM): the travel_
    /// of the first and the last of the readings since its last reading update that failed the
    /// gate but fitted the match's widened covariance, none more than half that travel after
    /// the one before (no first: none).
    std::optional<double> lostSinceTravel;
    double lostLastTravel = 0;
    /// Whether the right-angle constraint tied this wall to the reference wall (or it is the
    /// reference): it is applied once.
    bool squared = false;
    /// Whether the slab constraint tied this wall to its slab's other face (either of the
    /// two): it is applied once.
    bool slabbed = false;
    /// With point_updates = readings: the readings that updated it, which the radius is
    /// fitted to besides the sightings (refitRadiusToRanges, chooseReadingsRadius).
    std::vector<CylinderRange> ranges;
    /// With point_updates = readings: the latest fits to the sightings and to the ranges, and
    /// whether the radius in use is the sightings' (chooseReadingsRadius).
    CylinderFit sightingsFit, rangesFit;
    bool radiusFromSightings = false;
    bool savedRadius = false;  ///< From a saved map (addMap): its radius is a fitted one.
  };
  /// A fresh reading paired with the landmark it hit (a point landmark or a wall).
  struct ReadingPairing
  {
    std::size_t reading = 0;   ///< Index into StepFeatures::readings.
    std::size_t landmark = 0;  ///< Landmark index.
    double variance = 0;       ///< Of the range: the reading's own and point_range_std_m or wall_range_std_m.
    double radiusVariance = 0;  ///< Of `variance`, what a cylinder's radius adds (radiusRangeVariance).
    /// `variance` without point_reading_correlation_travel_m's count: the reading's alone.
    double varianceAlone = 0;
    /// Squared Mahalanobis distance (1 dof) at association over its gate's chi-square
    /// quantile (a wall's or a point's): below 1 it passes.
    double distance = 0;
  };
  /// An observation chosen to update landmark `landmark`, with its whitening.
  struct PendingUpdate
  {
    std::size_t landmark = 0;
    Measurement measurement;  ///< With the covariance the update uses (see correlationFactor).
    /// What the update adds to the detector's covariance (the problem's measurement).
    Matrix2 addedCovariance = Matrix2::Zero();
    /// The cylinder radius's part of the update's covariance (radiusCovariance), not recorded.
    Matrix2 modelCovariance = Matrix2::Zero();
    Matrix2 whitening = Matrix2::Identity();  ///< T = V^T L^-1 (see the class comment).
    Vector2 linearisedPrediction = Vector2::Zero();  ///< h at association time (unwrapping).
    Vector2 innovation = Vector2::Zero();            ///< z - h before the update.
    Vector2 bound2Sigma = Vector2::Zero();           ///< 2 sqrt(S_kk) before the update.
    Vector2 bound2SigmaAlone = Vector2::Zero();      ///< The same without addedCovariance.
    /// A point sighting within point_update_travel_m of its landmark's last update: recorded
    /// for the smoother only, and not the landmark's last update.
    bool betweenUpdates = false;
  };
  /// A confirmed candidate entering the map in this step's update.
  struct PendingLandmark
  {
    Measurement measurement;
    Segment extent;  ///< World frame, lines.
    int observations = 0;
    Vector2 anchor = Vector2::Zero();  ///< LandmarkInfo::anchor, chosen at confirmation.
  };
  enum class Phase
  {
    Predict,
    Update
  };

  /// Why the local-map match is tried in a step: not at all, the robot's position sigma, a
  /// wall that lost the robot, or a return to a landmark of the local group.
  enum class LocalMatchTrigger
  {
    None,
    Sigma,
    LostWall,
    Return
  };
  /// The merge constraint g(y_a, y_b) = 0 of "a and b are one landmark": its value d, its
  /// Jacobians with respect to the state's entries of a and of b (for points I and -I) and the
  /// covariance R of what it takes as known (a cylinder's radius). Lines are compared in the
  /// filter frame in a's writing (inWritingOf): b's (rho, alpha) or (-rho, alpha + pi).
  /// Cylinders (point_model = cylinder) are compared by their surface points facing the views
  /// of the one with the smaller radius: a state holds a centre once its radius is trusted and
  /// the surface point seen until then, so a column mapped once from each side (office: its
  /// centre with r = 0.17-0.26 m, and a point on the far side with r = 0) is one cylinder.
  struct MergeConstraint
  {
    Vector2 d;
    Matrix2 Ha, Hb;
    Matrix2 R = Matrix2::Zero();
  };

  // The state, its charts and the predicted measurements; one step (ekf_slam_filter.cpp).
  static std::size_t landmarkOffset(std::size_t index) { return kVehicleSize + 2 * index; }
  Eigen::Vector3d robotState() const;
  /// Landmark `index` in the filter frame: a point (x, y), a wall (rho, alpha).
  Vector2 landmarkState(std::size_t index) const;
  PredictedMeasurement predictRaw(std::size_t index) const;
  /// jacobians = observability_constrained: the rows of the unobservable directions (a global
  /// translation in x, in y, a rotation about the origin) for the robot at this step's
  /// prediction (3 x 3) and for landmark `index` at its first estimate (2 x 3).
  Eigen::Matrix<double, 5, 3> unobservableDirections(std::size_t index) const;
  /// Changes the Jacobians by robot and by landmark `index` as little as possible (the least
  /// squares change of their entries) so that they vanish on the unobservable directions.
  void constrainToObservable(std::size_t index, Matrix2x3& byRobot, Matrix2& byLandmark) const;
  void constrainToObservable(std::size_t index, Eigen::RowVector3d& byRobot, Eigen::RowVector2d& byLandmark) const;
  std::vector<Measurement> measurementsOf(const detect::StepFeatures& features,
                                          std::vector<Segment>& robotFrameSegments) const;
  Segment toWorld(const Segment& robotFrame) const;
  /// Whether one of the first `count` measurements (robot frame, their segments) is another
  /// sighting of the tentative `candidate` by the tentative list's own test.
  bool sightedBy(const TentativeLandmark& candidate, const std::vector<Measurement>& measurements,
                 const std::vector<Segment>& segments, std::size_t count) const;
  /// The divergence guard: the quick check after the prediction, after the step the quick
  /// check and this step's share of the full one (DivergenceGuard).
  void checkHealth(bool stepDone);
  /// Puts the frozen map's means and covariances back (see addMap).
  void restoreFrozenMap();
  /// The state's entries of landmark `index`: landmarkState's, a wall written about its anchor.
  Vector2 anchoredState(std::size_t index) const;
  /// Where a wall confirmed now is written about (LandmarkInfo::anchor).
  Vector2 newWallAnchor() const;
  /// d(filter-frame landmark) / d(state entries) of landmark `index` at direction `alpha`
  /// (the identity for points and unanchored walls).
  Matrix2 anchorJacobian(std::size_t index, double alpha) const;
  /// The landmarks in the filter's frame (landmarks() gives them in the world's).
  std::vector<results::Landmark> filterFrameLandmarks() const;
  /// A landmark from the filter's frame into the world's (`toWorld`) or back.
  results::Landmark shifted(results::Landmark landmark, bool toWorld) const;

  // Cylinder landmarks (ekf_slam_cylinders.cpp).
  /// Whether point landmarks are cylinders (point_model = cylinder).
  bool cylinders() const { return options_.pointModel == PointModel::Cylinder; }
  /// Where a cylinder's surface point is seen from, in the robot frame (cylinder_view_lag_m).
  Vector2 cylinderViewOffset() const { return {-options_.cylinderViewLagM, 0.0}; }
  /// Adds a sighting (the robot-frame surface point `z` of variance `variance` per axis, seen
  /// from the current robot state) to point landmark `index`.
  void addCylinderView(std::size_t index, const Vector2& z, double variance);
  /// Refits point landmark `index`'s radius to its sightings; when the fit is trusted, the
  /// radius takes its value and the centre moves by -dr times the mean view direction, so
  /// that the surface points predicted for the sightings stay where they were.
  void refitRadius(std::size_t index);
  /// Point_updates = readings: adds the reading of geometric range `range` (variance
  /// `variance`) from transducer position `transducer` (world frame) to point landmark
  /// `index`'s ranges (those of the whole run: no cylinder_fit_travel_m window; every other
  /// one dropped past kMaxCylinderRanges).
  void addCylinderRange(std::size_t index, const Vector2& transducer, double range, double variance);
  /// Point_updates = readings: refits point landmark `index`'s radius to its ranges (a
  /// reading's sigma of millimetres, against the centimetres of a TBF sighting); applied as
  /// refitRadius's fit.
  void refitRadiusToRanges(std::size_t index);
  /// Point_updates = readings: the radius of point landmark `index` from its two latest fits:
  /// the ranges' (millimetres, right for table legs and thin poles), except for a thick
  /// cylinder (kThickCylinderSigmas in the definition) or while the ranges' fit is not
  /// trusted, which take the sightings'. A range tells the radius only against the distance
  /// of the transducer positions, and those are the pose estimates of their time: driven
  /// round a column the readings pulled the path towards it while its radius was still
  /// wrong, and a fit to them keeps that error (column seed 3: 0.176 m from the EKF's
  /// transducer positions, 0.1995 m from the true ones, for a 0.2 m column). The sightings'
  /// fit rests on how the seen surface point moves across the view as it turns, which such a
  /// radial error hardly changes.
  void chooseReadingsRadius(std::size_t index);
  /// Applies a radius fit to point landmark `index` (see refitRadius).
  void applyRadiusFit(std::size_t index, const CylinderFit& fit);
  /// What the cylinder model leaves out for point landmark `index` seen from the robot now
  /// (robot frame; zero unless point_model = cylinder): the fitted radius's variance along
  /// the line of sight or, before a fit is trusted, cylinder_radius_prior_std_m's along how
  /// far the view direction has turned from the sightings' mean.
  Matrix2 radiusCovariance(std::size_t index) const;
  /// The same for a range reading of point landmark `index` from transducer position `sensor`
  /// (world frame): the variance the radius's uncertainty adds to the range (see the
  /// definition for which uncertainty).
  double radiusRangeVariance(std::size_t index, const Vector2& sensor) const;
  /// The paired point measurements of the step (the step's own, below `ownMeasurements`)
  /// become sightings of their landmarks, whose radii are refitted.
  void updateRadii(const AssociationProblem& problem, const JcbbResult& result,
                   std::size_t ownMeasurements);

  // Updates with raw readings (ekf_slam_readings.cpp).
  /// Whether readings update point landmarks (point_updates = readings) and walls
  /// (line_updates = readings).
  bool pointReadings() const;
  bool lineReadings() const;
  /// Whether readings update point landmark `index` (point_updates = readings, unless it is a
  /// cylinder thicker than point_readings_max_radius_m, which its features update).
  bool pointUpdatedByReadings(std::size_t index) const;
  /// The factor of a reading of point landmark `index` for point_reading_correlation_travel_m.
  double readingCorrelationFactor(std::size_t index) const;
  /// The predicted range of `reading` off landmark `index` (a point or a wall), with the Jacobians at the
  /// configured linearisation point (SlamOptions::jacobians).
  PredictedRange predictReading(std::size_t index, const detect::RangeReading& reading) const;
  /// The landmark `reading` hits, if it pairs with one (see SlamOptions::pointUpdates and
  /// lineUpdates); only landmarks below `mapped` (those mapped before this step) are candidates.
  /// When the echo is an updatable wall's but fails the gate against it, `gateRefusedWall`
  /// (if given) is set to that wall.
  std::optional<ReadingPairing> pairReading(std::size_t readingIndex, const detect::RangeReading& reading,
                                            std::size_t mapped,
                                            std::optional<std::size_t>* gateRefusedWall = nullptr) const;
  /// Whether `position` (world) lies on the side wall `index` was seen from
  /// (LandmarkInfo::facing; true when that is unknown).
  bool onSeenSide(std::size_t index, const Vector2& position) const;
  /// The stretch of wall `index` inside the cone of `reading`'s beam, with the foot of the
  /// transducer's normal (a wall-lobe echo comes from outside the cone), at the current estimate.
  Segment wallFootprint(std::size_t index, const detect::RangeReading& reading) const;
  /// Records a reading of transducer `sensor` that hit wall `index` with beam `footprint`:
  /// returns whether the transducer's previous reading of the wall failed the gate with a
  /// beam overlapping this one (along the wall), and keeps this one's footprint when it
  /// failed the gate itself (`refused`) (LandmarkInfo::refusedBeams).
  bool followsRefusedBeam(std::size_t index, std::size_t sensor, const Segment& footprint, bool refused);
  /// Wall openings (SlamOptions::wallOpeningDepthM): whether a reading of wall `index` with
  /// beam `footprint` and normal foot `foot` is held, its foot beyond the wall's seen extent
  /// and its footprint within wall_opening_margin_m of an opening (along the wall); and
  /// (addOpening) the recording of a long reading's footprint as an opening, joined with
  /// those it overlaps.
  bool nearOpening(std::size_t index, const Segment& footprint, const Vector2& foot) const;
  /// The foot of the normal from `reading`'s transducer onto wall `index` (current estimate).
  Vector2 wallFoot(std::size_t index, const detect::RangeReading& reading) const;
  /// Whether the normal from `reading`'s transducer onto wall `index` lies inside its cone.
  bool normalInCone(std::size_t index, const detect::RangeReading& reading) const;
  void addOpening(std::size_t index, const Segment& footprint);
  /// Lost walls (SlamOptions::localMatchLostWallTravelM): records a reading of wall `index` that
  /// failed the gate when it fits the match's widened covariance; and (wallLost) whether those
  /// readings say the wall has lost the robot.
  void recordLostWallReading(std::size_t index, const detect::RangeReading& reading);
  bool wallLost(std::size_t index) const;
  /// SlamOptions::lostWallsSigmaXyM: grows the robot's covariance when enough walls of the
  /// local group have lost it at once, and counts it (lostWallGrowths()).
  void growCovarianceForLostWalls();
  /// Pairs the step's readings that no updated wall used (`wallSensor`, by ring index) with
  /// the landmarks mapped before this step, keeps a jointly compatible set and updates
  /// the filter with each, one scalar update at a time.
  void updateWithReadings(const detect::StepFeatures& features, const std::vector<bool>& wallSensor,
                          std::size_t mapped, StepReport& report);
  /// The sensors of the line features that updated a wall this step (by ring index).
  std::vector<bool> wallSensorsUsed(const detect::StepFeatures& features, std::size_t ownMeasurements) const;

  // The walls' geometry priors (ekf_slam_walls.cpp).
  /// Every landmark's alpha (0 for points), before an update, for turnWallsAboutThemselves
  /// (empty unless jacobians = current, the only scheme that turns them).
  std::vector<double> lineDirections() const;
  /// After an update that turned walls (their alpha from `alphaBefore`): each turned about the
  /// middle of its seen extent, with jacobians = current (see the definition).
  void turnWallsAboutThemselves(const std::vector<double>& alphaBefore);
  /// [slam] right_angle_sigma_deg: each wall, once its seen extent is long enough, gets the
  /// constraint that it meets the map's first such wall at a multiple of 90 degrees.
  void squareWalls(StepReport& report);
  /// A scalar measurement of the walls' parameters alone, a structural prior (right angles,
  /// slabs): with a = P H^T, S = H P H^T + sigma^2 and innovation nu, x += a nu / S and
  /// P -= a a^T / S when nu^2 / S passes the 1-dof chi-square gate at `gateProbability` (1 = no
  /// gate; then true), the walls turned about themselves after (jacobians = current).
  bool wallPriorUpdate(const Eigen::VectorXd& a, double S, double nu, double gateProbability);
  /// [slam] slab_max_thickness_m: each wall, once its seen extent is long enough, gets the
  /// constraint that it lies slab_thickness_m behind the other face of its slab.
  void slabWalls(StepReport& report);
  /// How far the middle of wall `j`'s seen extent, taken onto the line `lineJ`, lies behind
  /// the line `lineK` (whose seen side is `facingK`): a slab's thickness, for slabWalls.
  double slabThickness(const Vector2& lineJ, const Vector2& middleJ, const Vector2& lineK,
                       const Vector2& facingK) const;

  // What a step's pairing becomes (ekf_slam_association.cpp).
  void forbidDistantWallPieces(AssociationProblem& problem, const std::vector<Segment>& segments) const;
  /// Chooses the updates among the pairings: at most the configured number of points and lines
  /// or, with `everyPairing` (an accepted local-map match), all of them.
  void chooseUpdates(const AssociationProblem& problem, const JcbbResult& result, StepReport& report,
                     bool everyPairing);
  double correlationFactor(const LandmarkInfo& landmark) const;
  /// Over how much travel one landmark type's features err alike ([slam]
  /// point_correlation_travel_m, line_correlation_travel_m; 0 = independent).
  double correlationTravel(results::LandmarkType type) const;
  /// Records an update of `landmark` at the current travel for correlationFactor.
  void recordUpdateTravel(LandmarkInfo& landmark) const;
  /// The covariance the smoother is given for an update's sighting (finishStep).
  Matrix2 smootherCovariance(const PendingUpdate& u) const;
  void computeWhitening(const AssociationProblem& problem);
  /// Unpaired measurements among the first `ownMeasurements` (the step's own, not the local
  /// map's candidates) go to the tentative list or, confirmed, into the map.
  void handleUnpaired(const AssociationProblem& problem, const JcbbResult& result,
                      const std::vector<Segment>& segments, StepReport& report,
                      std::size_t ownMeasurements);
  /// The map line an unpaired wall piece retraces (see retrace_line_rho_gate_m), if any.
  std::optional<std::size_t> retracedMapLine(const Vector2& worldLine, const Segment& worldSegment) const;
  /// True when the piece `segment` on world line `line` lies on the wall `wall` seen over
  /// `wallExtent` (the retrace gates and line_extent_gap_m).
  bool onWall(const Vector2& wall, const Segment& wallExtent, const Vector2& line, const Segment& segment) const;
  void finishStep(StepReport& report);
  void growPairedLineExtents(const AssociationProblem& problem, const JcbbResult& result,
                             const std::vector<Segment>& segments);
  /// The robot part of the local match's widening on the variance of h (zero for a wall the
  /// match did not recognise this step), and on the covariance of two such readings.
  double matchWidening(std::size_t landmark, const PredictedRange& h) const;
  double matchWidening(std::size_t a, const PredictedRange& ha, std::size_t b, const PredictedRange& hb) const;

  // The local match and merging duplicates (ekf_slam_map_upkeep.cpp).
  /// Whether the local-map match should run this step (see SlamOptions::localMatch).
  LocalMatchTrigger localMatchWanted(const AssociationProblem& problem, const JcbbResult& result) const;
  /// local_match_requires_return: whether an accepted match's pairings recognise a return, a
  /// landmark last seen local_match_revisit_travel_m ago or more that the step's own
  /// association did not pair with the same measurement.
  bool recognisesReturn(const JcbbResult& stepResult, const JcbbResult& localResult,
                        const std::vector<LandmarkPrediction>& group) const;
  /// The landmarks (indices) within local_match_radius_m of the robot.
  std::vector<std::size_t> localGroup() const;
  /// Marks the landmarks paired in this step as seen.
  void markSeen(const AssociationProblem& problem, const JcbbResult& result);
  /// Merges duplicate landmarks (see SlamOptions::mergeDuplicates), lines whose extents lie
  /// within `lineGapM` along the line; returns the merges.
  std::vector<results::LandmarkMerge> mergeDuplicates(double lineGapM);
  MergeConstraint mergeConstraint(std::size_t a, std::size_t b) const;
  /// A point landmark's radius and its sigma as its state entry stands with them: (0, 0) for
  /// the surface point seen (lines, point_model = point, a cylinder before a fit is trusted).
  std::pair<double, double> stateRadius(std::size_t index) const;
  /// Whether landmarks a and b pass the merge test (`gate`: merge_chi2_probability's 2-dof
  /// quantile), and their squared distance if so.
  std::optional<double> mergeDistance(std::size_t a, std::size_t b, double lineGapM, double gate) const;
  /// Applies "landmark `absorbed` equals landmark `into`" and removes `absorbed` from the state.
  void mergeInto(std::size_t into, std::size_t absorbed);

  // The filter's state besides CKalmanFilterCapable's.
  SlamOptions options_;
  OdometryNoiseModel odometryNoise_;
  TentativeLandmarks tentative_;
  std::vector<LandmarkInfo> landmarks_;
  int nextId_ = 0;  ///< The id of the next landmark created.
  std::size_t localMatches_ = 0;  ///< Accepted local-map matches since start().
  std::size_t lostWallGrowths_ = 0;  ///< growCovarianceForLostWalls() growths since start().
  bool frozen_ = false;
  std::vector<results::Landmark> frozenMap_;  ///< The map as loaded, when frozen (filter frame).
  /// The map as given to addMap, when frozen (world frame): landmarks() reports these
  /// parameters and covariances, bit for bit. The state's copy went into the filter's frame and
  /// a line's anchor and back, which rounds in the last bit.
  std::vector<results::Landmark> frozenGiven_;
  /// The filter's frame is the world's moved to the robot's start position: the state holds
  /// x - origin_ for every position (robotPose, landmarks and addMap convert). A wall's
  /// (rho, alpha) is written about the frame's origin, so with first-estimates Jacobians its
  /// linearisation error grows with the distance from there: home_like moved 20 m from its
  /// log's origin broke (seeds 1-10, EKF ATE 2-5 mm -> 4-285 mm, robot NEES mean 3.3 -> 1315).
  /// From the start the lever arms are the robot's own travel, as for a log whose odometry
  /// starts at zero.
  Vector2 origin_ = Vector2::Zero();
  // State of the step being processed.
  Phase phase_ = Phase::Predict;
  Eigen::Vector3d increment_ = Eigen::Vector3d::Zero();
  std::size_t step_ = 0;
  double time_ = 0;
  std::size_t stepsProcessed_ = 0;
  DivergenceGuard guard_;
  double travel_ = 0;  ///< Distance driven since start(), by odometry (m).
  /// The robot pose's first estimate at the last step: its prediction x_{k|k-1} (the start
  /// pose before the first step). The first-estimates motion Jacobian is taken between it and
  /// the next prediction.
  Eigen::Vector3d predictedRobot_ = Eigen::Vector3d::Zero();
  std::vector<PendingUpdate> updates_;
  /// point_updates = readings, and motion lines with line_updates = readings: the pairings
  /// chosen as features mode would update with (same selection and covariance), recorded as
  /// associations (the smoother's sightings) without updating the filter.
  std::vector<PendingUpdate> recordedOnly_;
  /// Walls an accepted local-map match recognised this step, whose readings are gated with the
  /// match's widened robot covariance (SlamOptions::localMatchGatesWallReadings).
  std::vector<std::size_t> matchedWalls_;
  std::map<std::size_t, std::size_t> updateOfLandmark_;  ///< landmark index -> updates_ index
  std::vector<std::pair<std::size_t, std::size_t>> updatePairs_;  ///< (measurement, prediction)
  std::vector<PendingLandmark> newLandmarks_;
  mutable std::size_t nextNewLandmark_ = 0;
  std::vector<results::Association> newLandmarkRecords_;
};

}  // namespace sonarslam::slam
