// SonarSlam: the detectors and the EKF-SLAM of `sonarslam slam`, fed observation by observation.
//
// The step a ring observation makes is built exactly as io::readRun builds it (latest odometry,
// the scan read by core/observation_conversion.h's ObservationScans: the ring of the sensor
// label, whole or listed in part), then goes through detect::FeatureDetector and slam::SlamRun
// as in `sonarslam slam`: the same numbers on the same log.

#include <sonarslam/sonarslam.h>

#include <sonarslam/core/observation_conversion.h>
#include <sonarslam/core/option_reader.h>
#include <sonarslam/core/sonar_readings.h>
#include <sonarslam/detect/feature_detector.h>
#include <sonarslam/slam/odometry_noise_options.h>
#include <sonarslam/slam/output_pose_options.h>
#include <sonarslam/slam/slam_options.h>
#include <sonarslam/slam/slam_run.h>

#include "map_file.h"

#include <mrpt/config/CConfigFile.h>
#include <mrpt/obs/CActionCollection.h>
#include <mrpt/obs/CActionRobotMovement2D.h>
#include <mrpt/obs/CObservationOdometry.h>
#include <mrpt/obs/CObservationRange.h>
#include <mrpt/obs/CSensoryFrame.h>
#include <mrpt/opengl/CEllipsoid2D.h>
#include <mrpt/opengl/CSetOfLines.h>
#include <mrpt/opengl/CSetOfObjects.h>
#include <mrpt/opengl/stock_objects.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>
#include <sstream>

namespace sonarslam
{
namespace
{
/// The sections SonarSlam reads (their keys checked strictly by the option loaders).
const std::vector<std::string> kReadSections = {"ring_timing", "input", "tbf", "wall_rejection",
                                                "line_detector", "motion_lines", "slam",
                                                "odometry_noise", "output_pose"};
/// The other sections of config/default.ini and of the `sonarslam` commands' configurations
/// (scoring, the MRPT baseline, the smoother, text import): accepted, not read, so that one
/// INI file serves the program and the robot. Their keys are checked by the commands that
/// read them, not here.
const std::vector<std::string> kOtherSections = {"detection_scoring", "slam_mrpt_baseline",
                                                 "smoother", "smoother_oracle", "text_log"};

/// A section neither list holds is a ConfigurationError naming it (`source`: the file, or
/// "the configuration").
void rejectUnknownSections(const mrpt::config::CConfigFileBase& config, const std::string& source)
{
  std::vector<std::string> sections;
  config.getAllSections(sections);
  const auto listed = [](const std::vector<std::string>& list, const std::string& name) {
    return std::find(list.begin(), list.end(), name) != list.end();
  };
  for (const std::string& section : sections)
  {
    if (section.empty() || listed(kReadSections, section) || listed(kOtherSections, section))
      continue;
    std::string known;
    for (const auto* list : {&kReadSections, &kOtherSections})
      for (const auto& name : *list) known += (known.empty() ? "" : ", ") + name;
    throw ConfigurationError("sonarslam: " + source + ": unknown section [" + section +
                             "] (sections of sonarslam's configuration: " + known + ")");
  }
}

/// The options of every section SonarSlam reads, strictly (unknown keys and sections are
/// errors).
struct Options
{
  detect::DetectorOptions detectors;
  slam::SlamOptions slam;
  slam::OdometryNoiseOptions odometryNoise;
  slam::OutputPoseOptions outputPose;

  static Options from(const mrpt::config::CConfigFileBase& config, const std::string& source)
  {
    rejectUnknownSections(config, source);
    Options o;
    try
    {
      o.detectors = detect::DetectorOptions::fromConfig(config);
      o.slam.loadFromConfigFile(config, "slam");
      o.odometryNoise.loadFromConfigFile(config, "odometry_noise");
      o.outputPose.loadFromConfigFile(config, "output_pose");
    }
    catch (const ConfigError& e)
    {
      throw ConfigurationError(std::string("sonarslam: ") + e.what());
    }
    return o;
  }
};

const mrpt::config::CConfigFile& existingFile(const std::string& path,
                                              std::optional<mrpt::config::CConfigFile>& file)
{
  if (!std::filesystem::is_regular_file(path))
    throw ConfigurationError("sonarslam: config file " + path + " does not exist");
  try
  {
    rejectDuplicateKeys(path);
  }
  catch (const ConfigError& e)
  {
    throw ConfigurationError(std::string("sonarslam: ") + e.what());
  }
  file.emplace(path);
  return *file;
}

std::string timeText(double t)
{
  std::ostringstream s;
  s.precision(15);
  s << t << " s";
  return s.str();
}

bool finite(const Pose2& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.phi); }

/// What a robot needs of the records: the latest pose. A robot runs for hours, so the facade
/// keeps no trajectory, association or innovation rows (slam::RecordMemory would grow by about
/// 4 MB an hour at 10 Hz), only the last step's pose and covariance.
class LatestPose : public slam::RecordSink
{
 public:
  void record(const results::PoseEstimate& pose, const slam::StepReport&) override { last = pose; }
  std::optional<results::PoseEstimate> last;
};
}  // namespace

struct SonarSlam::Impl
{
  explicit Impl(const Options& o)
      : options(o),
        detector(o.detectors),
        run(o.slam, o.odometryNoise.model, latest, o.outputPose.settings)
  {
  }

  /// After a failure of the filter every call throws FilterError naming it.
  void requireWorking() const
  {
    if (failure)
      throw FilterError("sonarslam: the filter failed earlier and cannot go on (" + *failure +
                        "); start a new SonarSlam");
  }

  /// Observations after finish(): the run is over.
  void requireRunning() const
  {
    requireWorking();
    if (finished)
      throw ObservationError("sonarslam: the run was ended by finish(); start a new SonarSlam");
  }

  /// A sonar ring observation: one step. Everything that can reject it is checked before any
  /// state changes: the scan is read on the known ring without taking it in
  /// (ObservationScans::check), the detectors undo a step they refuse (ReadingTimeline::next
  /// undoes itself), and only a step they accept is taken in (ObservationScans::commit: the
  /// ring and the latest values the next partial observations are read on). A failure of the
  /// filter leaves the facade failed.
  void onRange(const mrpt::obs::CObservationRange& range)
  {
    const double time = mrpt::Clock::toDouble(range.timestamp);
    if (!std::isfinite(time))
      throw ObservationError("sonarslam: the sonar observation '" + range.sensorLabel +
                             "' has no valid timestamp");
    if (lastRangeTime && time < *lastRangeTime)
      throw ObservationError("sonarslam: the sonar observation's timestamp " + timeText(time) +
                             " is earlier than the previous one's (" + timeText(*lastRangeTime) +
                             ", step " + std::to_string(run.counts().steps - 1) +
                             "): observations must come in time order");
    Step step;
    try
    {
      // The whole ring, or part of the ring its label's first observation listed.
      step.scan = scans.check(range);
    }
    catch (const std::invalid_argument& e)  // names the observation's label and the sonar id
    {
      throw ObservationError("sonarslam: the sonar observation at " + timeText(time) +
                             " is unusable: " + e.what());
    }
    if (!odometry)
    {
      // No step, but the ring is known from it, as `sonarslam slam` reads a log: the
      // observations of part of the ring that follow it are read on it.
      scans.commit(range.sensorLabel, step.scan);
      throw ObservationError("sonarslam: the sonar observation '" + range.sensorLabel + "' at " +
                             timeText(time) + " comes before any odometry (CObservationOdometry "
                             "or CActionRobotMovement2D): its pose is unknown");
    }
    step.index = run.counts().steps;
    step.time = time;
    step.odometry = *odometry;
    detect::StepFeatures features;
    try
    {
      features = detector.process(step);
    }
    catch (const ReadingStreamError& e)  // a reading in an odometry gap: the detector undid it
    {
      throw ObservationError("sonarslam: the sonar observation at " + timeText(time) +
                             " is rejected: " + e.what());
    }
    catch (const ConfigError& e)  // a ring the [ring_timing] schedule does not fit
    {
      throw ObservationError("sonarslam: the sonar observation at " + timeText(time) +
                             " does not fit the configuration: " + e.what());
    }
    catch (const std::exception& e)
    {
      failure = "the detectors at step " + std::to_string(step.index) + ": " + e.what();
      throw FilterError("sonarslam: " + *failure);
    }
    scans.commit(range.sensorLabel, step.scan);  // the detectors took the step
    lastRangeTime = time;
    try
    {
      run.process(features);
    }
    catch (const std::exception& e)  // slam::DivergenceError, or a feature the filter refused
    {
      failure = std::string("the EKF at step ") + std::to_string(step.index) + ": " + e.what();
      throw FilterError("sonarslam: " + *failure);
    }
  }

  void onObservation(const mrpt::obs::CObservation& observation)
  {
    if (const auto* odo = dynamic_cast<const mrpt::obs::CObservationOdometry*>(&observation))
    {
      const double time = mrpt::Clock::toDouble(odo->timestamp);
      const Pose2 pose = odo->odometry.asTPose();
      if (!finite(pose) || !std::isfinite(time))
        throw ObservationError("sonarslam: the odometry observation at " + timeText(time) +
                               " has a pose or timestamp that is not finite (" +
                               odo->odometry.asString() + ")");
      if (lastOdometryTime && time < *lastOdometryTime)
        throw ObservationError("sonarslam: the odometry observation's timestamp " + timeText(time) +
                               " is earlier than the previous one's (" +
                               timeText(*lastOdometryTime) + "): observations must come in time order");
      odometry = pose;
      lastOdometryTime = time;
    }
    else if (const auto* range = dynamic_cast<const mrpt::obs::CObservationRange*>(&observation))
      onRange(*range);
  }

  Options options;
  detect::FeatureDetector detector;
  LatestPose latest;  ///< Before `run`, which records into it.
  slam::SlamRun run;
  std::optional<Pose2> odometry;
  std::optional<double> lastOdometryTime, lastRangeTime;
  ObservationScans scans;  ///< The rings by sensor label, with their latest values.
  std::vector<results::Landmark> loadedMap;  ///< By loadMap, until the first step.
  std::optional<std::string> failure;        ///< What failed in the filter, if it did.
  bool finished = false;                     ///< finish() ran.
};

SonarSlam::SonarSlam(const mrpt::config::CConfigFileBase& config)
    : impl_(std::make_unique<Impl>(Options::from(config, "the configuration")))
{
}

SonarSlam::SonarSlam(const std::string& iniPath)
{
  std::optional<mrpt::config::CConfigFile> file;
  impl_ = std::make_unique<Impl>(Options::from(existingFile(iniPath, file), iniPath));
}

SonarSlam::~SonarSlam() = default;
SonarSlam::SonarSlam(SonarSlam&&) noexcept = default;
SonarSlam& SonarSlam::operator=(SonarSlam&&) noexcept = default;

void SonarSlam::processObservation(const mrpt::obs::CObservation::Ptr& observation)
{
  impl_->requireRunning();
  if (!observation) throw ObservationError("sonarslam: processObservation got a null observation");
  impl_->onObservation(*observation);
}

void SonarSlam::processActionObservation(const mrpt::obs::CActionCollection& action,
                                         const mrpt::obs::CSensoryFrame& observations)
{
  impl_->requireRunning();
  for (const auto& obs : observations)
    if (!obs) throw ObservationError("sonarslam: the sensory frame holds an empty observation");
  // The odometry pose accumulates the movements' mean increments, from the origin; a
  // movement that is not finite rejects the whole entry before anything changes.
  Pose2 odometry = impl_->odometry.value_or(Pose2(0, 0, 0));
  for (const auto& a : action)
    if (const auto* motion = dynamic_cast<const mrpt::obs::CActionRobotMovement2D*>(a.get()))
    {
      if (!motion->poseChange)
        throw ObservationError("sonarslam: a CActionRobotMovement2D without its pose change");
      const Pose2 increment = motion->poseChange->getMeanVal().asTPose();
      if (!finite(increment))
        throw ObservationError("sonarslam: a CActionRobotMovement2D's pose change is not finite (" +
                               motion->poseChange->getMeanVal().asString() + ")");
      odometry = compose(odometry, increment);
    }
  impl_->odometry = odometry;
  // Other observations first (a CObservationOdometry in the frame describes the ring's
  // instant), the rings last.
  for (const auto& obs : observations)
    if (!IS_CLASS(*obs, mrpt::obs::CObservationRange)) impl_->onObservation(*obs);
  for (const auto& obs : observations)
    if (IS_CLASS(*obs, mrpt::obs::CObservationRange)) impl_->onObservation(*obs);
}

mrpt::poses::CPosePDFGaussian SonarSlam::currentPose() const
{
  mrpt::poses::CPosePDFGaussian pdf;
  if (!impl_->latest.last) return pdf;
  const results::PoseEstimate& last = *impl_->latest.last;
  pdf.mean = mrpt::poses::CPose2D(last.pose.x, last.pose.y, last.pose.phi);
  pdf.cov = mrpt::math::CMatrixDouble33(last.covariance);
  return pdf;
}

mrpt::poses::CPose2D SonarSlam::outputPose() const
{
  const slam::OutputPose& output = impl_->run.outputPose();
  if (!output.started()) return mrpt::poses::CPose2D();
  const Pose2& p = output.last().pose;
  return mrpt::poses::CPose2D(p.x, p.y, p.phi);
}

std::size_t SonarSlam::outputPoseResets() const { return impl_->run.outputPose().resets(); }

std::size_t SonarSlam::steps() const { return impl_->run.counts().steps; }

Calibration SonarSlam::calibration() const
{
  const slam::SlamRun& run = impl_->run;
  Calibration c;
  c.turnScaleError = run.turnScaleError();
  c.turnScaleErrorSigma = run.turnScaleErrorSigma();
  c.headingDriftRadPerM = run.headingDrift();
  c.headingDriftSigma = run.headingDriftSigma();
  c.rangeScaleError = run.rangeScaleError();
  c.rangeScaleErrorSigma = run.rangeScaleErrorSigma();
  return c;
}

std::vector<Landmark> SonarSlam::landmarks() const
{
  // Before the first step the filter has not started: the map is the one loaded, if any.
  return steps() == 0 ? impl_->loadedMap : impl_->run.map();
}

void SonarSlam::getAs3DObject(mrpt::opengl::CSetOfObjects& out) const
{
  using namespace mrpt::opengl;
  out.clear();
  auto lines = CSetOfLines::Create();
  lines->setName("line landmarks");
  lines->setColor_u8(mrpt::img::TColor(20, 90, 200));
  lines->setLineWidth(2);
  for (const Landmark& l : landmarks())
  {
    if (l.type == results::LandmarkType::Line)
    {
      if (l.extent)
        lines->appendLine((*l.extent)[0].x, (*l.extent)[0].y, 0, (*l.extent)[1].x,
                          (*l.extent)[1].y, 0);
      continue;
    }
    auto ellipse = CEllipsoid2D::Create();
    ellipse->setName("point landmark " + std::to_string(l.id));
    ellipse->setColor_u8(mrpt::img::TColor(200, 0, 200));
    ellipse->setQuantiles(2.447);  // 95 % of a 2-dof Gaussian
    ellipse->setCovMatrix(mrpt::math::CMatrixDouble22(l.covariance));
    ellipse->setLocation(l.params.x(), l.params.y(), 0);
    out.insert(ellipse);
  }
  out.insert(lines);
  const mrpt::poses::CPosePDFGaussian robot = currentPose();
  auto axes = stock_objects::CornerXYSimple(0.3f, 2.0f);
  axes->setName("robot");
  axes->setPose(mrpt::poses::CPose3D(robot.mean));
  out.insert(axes);
  auto position = CEllipsoid2D::Create();
  position->setName("robot position");
  position->setColor_u8(mrpt::img::TColor(20, 160, 40));
  position->setQuantiles(2.447);
  position->setCovMatrix(mrpt::math::CMatrixDouble22(robot.cov.blockCopy<2, 2>(0, 0)));
  position->setLocation(robot.mean.x(), robot.mean.y(), 0);
  out.insert(position);
}

std::size_t SonarSlam::finish()
{
  impl_->requireWorking();
  if (impl_->finished) return 0;
  impl_->finished = true;
  try
  {
    return impl_->run.finish().size();
  }
  catch (const std::exception& e)  // slam::DivergenceError in a merge's update
  {
    impl_->failure = std::string("the final merge pass: ") + e.what();
    throw FilterError("sonarslam: " + *impl_->failure);
  }
}

void SonarSlam::saveMap(const std::string& path) const { facade::writeMap(path, impl_->run.map()); }

void SonarSlam::loadMap(const std::string& path, bool localizeOnly)
{
  if (steps() > 0)
    throw MapFileError("sonarslam: loadMap(" + path + ") after " + std::to_string(steps()) +
                       " steps: a map is loaded before the first step");
  std::vector<results::Landmark> map = facade::readMap(path);
  try
  {
    impl_->run.startFromMap(map, localizeOnly);
  }
  catch (const std::invalid_argument& e)
  {
    throw MapFileError("sonarslam: loadMap: " + path + ": " + e.what());
  }
  impl_->loadedMap = std::move(map);
}

}  // namespace sonarslam
