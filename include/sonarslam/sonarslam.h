#pragma once
/// sonarslam for a robot program: the one header it includes.
///
///     #include <sonarslam/sonarslam.h>
///
///     sonarslam::SonarSlam slam("config/default.ini");
///     for (each observation the robot receives, in time order)
///     {
///       slam.processObservation(observation);  // CObservationOdometry, CObservationRange
///       const mrpt::poses::CPosePDFGaussian pose = slam.currentPose();  // map frame
///       const mrpt::poses::CPose2D steerBy = slam.outputPose();  // without the jumps
///     }
///     slam.saveMap("map.json");
///
/// SonarSlam runs what `sonarslam slam` runs, observation by observation: each sonar ring
/// observation (CObservationRange) becomes one step with the latest odometry pose, goes through
/// the detectors ([ring_timing], [input], [tbf], [wall_rejection], [line_detector],
/// [motion_lines]) and updates the EKF-SLAM ([slam], [odometry_noise]) and the navigation
/// output pose ([output_pose]). On the same log it gives
/// the same trajectory as `sonarslam slam`, number for number. The map frame is the odometry
/// frame's pose at the first step (the filter starts there).
///
/// Errors are sonarslam::Error (std::runtime_error) subclasses whose message names the problem.
/// A rejected observation leaves the estimate as it was: the next observations are processed
/// as if it had never come (except that a ring before any odometry makes its ring known).

#include <sonarslam/results/landmark.h>

#include <mrpt/obs/CObservation.h>
#include <mrpt/poses/CPose2D.h>
#include <mrpt/poses/CPosePDFGaussian.h>

#include <cstddef>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace mrpt::config
{
class CConfigFileBase;
}
namespace mrpt::obs
{
class CActionCollection;
class CSensoryFrame;
}  // namespace mrpt::obs
namespace mrpt::opengl
{
class CSetOfObjects;
}

namespace sonarslam
{
/// A map landmark in the map frame: id, type, parameters, covariance, extent (lines).
using Landmark = results::Landmark;

/// Every problem SonarSlam reports.
struct Error : std::runtime_error
{
  using std::runtime_error::runtime_error;
};

/// A configuration that cannot be used: an unknown section or key, a value out of range, a
/// missing file.
struct ConfigurationError : Error
{
  using Error::Error;
};

/// An observation that was rejected (out of time order, a sonar ring before any odometry, an
/// unusable ring geometry or range). The estimate is unchanged.
struct ObservationError : Error
{
  using Error::Error;
};

/// A map file that cannot be loaded or written.
struct MapFileError : Error
{
  using Error::Error;
};

/// The filter failed on an accepted observation (it diverged: a state that is not finite, a
/// covariance that is not positive definite; or an internal error). The SonarSlam cannot go
/// on: every later processObservation / processActionObservation throws FilterError naming
/// the failure; the queries return the state as it was left.
struct FilterError : Error
{
  using Error::Error;
};

/// Sonar feature-based EKF-SLAM (TBF points and ring lines) fed with MRPT observations.
/// What the filter has learnt of the robot's sensors, each with its standard deviation
/// (SonarSlam::calibration): the odometry's turn scale error s (a reported turn dtheta is taken
/// as dtheta (1 + s)), its heading drift c per metre driven (unequal wheel radii: a forward
/// increment dx turns the robot by c dx), and the sonar's range scale error k (a raw reading of
/// geometric range d reads d (1 + k): the speed of sound the electronics assume against the
/// air's). Each starts at 0 with its [slam] initial_sigma_*; one held at 1e-9 stays there, and k
/// moves only when raw readings update landmarks. These are metrics.json's turn_scale_error,
/// heading_drift_rad_per_m and range_scale_error; a robot can log them to recalibrate its
/// odometry (`sonarslam calibrate` fits the first two against a reference).
struct Calibration
{
  double turnScaleError = 0, turnScaleErrorSigma = 0;
  double headingDriftRadPerM = 0, headingDriftSigma = 0;
  double rangeScaleError = 0, rangeScaleErrorSigma = 0;
};

class SonarSlam
{
 public:
  /// The sections of config/default.ini; absent sections and keys keep their defaults. A
  /// section that is not one of sonarslam's, and an unknown key in a section SonarSlam reads
  /// ([ring_timing], [input], [tbf], [wall_rejection], [line_detector], [motion_lines], [slam],
  /// [odometry_noise], [output_pose]), is a ConfigurationError naming it; the other sections of
  /// config/default.ini are accepted and not read.
  explicit SonarSlam(const mrpt::config::CConfigFileBase& config);
  /// Same, from an INI file; throws ConfigurationError naming the file when it does not exist.
  explicit SonarSlam(const std::string& iniPath);
  ~SonarSlam();
  SonarSlam(SonarSlam&&) noexcept;
  SonarSlam& operator=(SonarSlam&&) noexcept;
  SonarSlam(const SonarSlam&) = delete;
  SonarSlam& operator=(const SonarSlam&) = delete;

  /// Observations in time order, as a robot receives them or a rawlog holds them:
  /// CObservationOdometry sets the odometry pose, each CObservationRange (the sonar ring) is a
  /// step; other classes are ignored. A CObservationRange may list part of the ring (a driver
  /// that publishes one range per ping, e.g. a ROS sensor_msgs/Range per transducer,
  /// converted): once an observation of its sensor label listed the whole ring, one listing
  /// some of its sensors is a step in which only those have fresh readings, as `sonarslam
  /// slam` reads such a log (ObservationScans in core/observation_conversion.h).
  ///
  /// Throws ObservationError for a null pointer, a timestamp earlier than the previous
  /// observation of its class, a ring observation before any odometry (no step; but, as in
  /// `sonarslam slam`, its label's ring is known from it), an odometry pose that is not
  /// finite, a ring observation MRPT's fields make unusable (missing sensor poses, NaN ranges;
  /// a sonar id, pose or beam its label's ring does not have: the message names the label and
  /// the id), a ring that does not fit the [ring_timing] schedule, or a ring with a reading in
  /// an odometry gap longer than [input] max_odometry_gap_s; the estimate, and the ring and
  /// values later observations are read on, are then unchanged. Throws FilterError when the
  /// filter fails (see FilterError).
  void processObservation(const mrpt::obs::CObservation::Ptr& observation);

  /// The action/sensory-frame rawlog layout: the CActionRobotMovement2D increments of `action`
  /// move the odometry pose (from the origin at the first), then the frame's observations are
  /// processed, the sonar rings last (as `sonarslam slam` reads such a log).
  void processActionObservation(const mrpt::obs::CActionCollection& action,
                                const mrpt::obs::CSensoryFrame& observations);

  /// The robot's pose and its covariance (x, y, yaw) in the map frame after the last step; the
  /// origin with zero covariance before the first.
  mrpt::poses::CPosePDFGaussian currentPose() const;
  /// The navigation output pose in the map frame after the last step (the origin before the
  /// first): the pose to steer by. It follows every odometry increment and takes the EKF's
  /// corrections in at the bounded rates of [output_pose] (so a loop closure moves it by at
  /// most max_correction_m_per_m per metre driven, not by centimetres at once), or with
  /// absorb_travel_m / absorb_heading_travel_m as gaps decaying over that travel beyond their
  /// dead bands; a gap of at least reset_m / reset_deg makes it jump onto currentPose(), and
  /// outputPoseResets() counts those jumps. With [output_pose] correction = immediate it is
  /// currentPose()'s mean.
  mrpt::poses::CPose2D outputPose() const;
  /// How often outputPose() jumped onto the EKF's pose (a gap at a reset threshold).
  std::size_t outputPoseResets() const;
  /// The number of steps (sonar ring observations) processed.
  std::size_t steps() const;
  /// The filter's odometry and range calibration after the last step (see Calibration); the
  /// priors before the first.
  Calibration calibration() const;
  /// The map: points (x, y) and lines (rho, alpha) with covariances, line extents.
  std::vector<Landmark> landmarks() const;
  /// The map and the robot as MRPT opengl objects, for a robot's GUI: a 95 % ellipse per point
  /// landmark, a segment per line landmark's extent, the robot's position ellipse and axes.
  /// Replaces the contents of `out`.
  void getAs3DObject(mrpt::opengl::CSetOfObjects& out) const;
  /// Ends a mapping run: the merge pass after the last step ([slam] final_merge_line_gap_m;
  /// e.g. the wall pieces either side of a door become one landmark), as `sonarslam slam` runs
  /// it before writing map.json. Call it before saveMap() at the end; returns the number of
  /// merges (0 when the key is 0, its default, and on a second call). Afterwards
  /// processObservation and processActionObservation throw ObservationError.
  std::size_t finish();
  /// Writes the map as map.json (the file `sonarslam slam` writes), atomically; throws
  /// MapFileError naming the file when it cannot be written.
  void saveMap(const std::string& path) const;
  /// Starts from the map in a map.json: the next step's odometry pose is the robot's start in
  /// that map's frame. With `localizeOnly` the map is frozen (no landmark moves or is added,
  /// only the robot is estimated); otherwise mapping goes on from it. Must come before the
  /// first step. Throws MapFileError naming the file and the problem for a file that is no
  /// map.json; the estimate is then unchanged.
  void loadMap(const std::string& path, bool localizeOnly);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sonarslam
