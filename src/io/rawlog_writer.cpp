// Writes a run as an MRPT rawlog in either of MRPT's two formats.

#include <mrpt/io/CFileGZOutputStream.h>
#include <mrpt/obs/CActionCollection.h>
#include <mrpt/obs/CActionRobotMovement2D.h>
#include <mrpt/obs/CObservationComment.h>
#include <mrpt/obs/CObservationOdometry.h>
#include <mrpt/obs/CObservationRange.h>
#include <mrpt/obs/CObservationRobotPose.h>
#include <mrpt/obs/CSensoryFrame.h>
#include <mrpt/serialization/CArchive.h>
#include <sonarslam/core/atomic_file.h>
#include <sonarslam/core/observation_conversion.h>
#include <sonarslam/io/rawlog_writer.h>
#include "io/scenario_comment.h"

#include <stdexcept>

namespace sonarslam::io
{
namespace
{
mrpt::Clock::time_point timestampOf(double seconds) { return mrpt::Clock::fromDouble(seconds); }

mrpt::obs::CObservationRange::Ptr rangeObservation(const Step& step,
                                                  const RawlogWriteOptions& options)
{
  auto obs = mrpt::obs::CObservationRange::Create();
  scanToObservation(step.scan, *obs, options.noEchoValue);
  obs->sensorLabel = options.sonarLabel;
  obs->timestamp = timestampOf(step.time);
  return obs;
}

mrpt::obs::CObservationRobotPose::Ptr truthObservation(const Step& step,
                                                      const RawlogWriteOptions& options)
{
  auto obs = mrpt::obs::CObservationRobotPose::Create();
  obs->sensorLabel = options.groundTruthLabel;
  obs->timestamp = timestampOf(step.time);
  obs->pose.mean = mrpt::poses::CPose3D(mrpt::poses::CPose2D(*step.truth));
  obs->pose.cov.setZero();
  return obs;
}

mrpt::obs::CObservationComment::Ptr scenarioObservation(const std::vector<Step>& steps,
                                                        const RawlogWriteOptions& options)
{
  auto comment = mrpt::obs::CObservationComment::Create();
  makeScenarioComment(*options.scenarioText, steps.empty() ? 0.0 : steps.front().time, *comment);
  return comment;
}

void writeObservationSequence(mrpt::serialization::CArchive& out, const std::vector<Step>& steps,
                              const RawlogWriteOptions& options)
{
  if (options.scenarioText) out << *scenarioObservation(steps, options);
  for (const Step& step : steps)
  {
    auto odometry = mrpt::obs::CObservationOdometry::Create();
    odometry->sensorLabel = "ODOMETRY";
    odometry->timestamp = timestampOf(step.time);
    odometry->odometry = mrpt::poses::CPose2D(step.odometry);
    out << *odometry;
    if (step.truth) out << *truthObservation(step, options);
    out << *rangeObservation(step, options);
  }
}

mrpt::obs::CActionCollection odometryAction(const Pose2& increment, double time)
{
  mrpt::obs::CActionRobotMovement2D motion;
  motion.timestamp = timestampOf(time);
  mrpt::obs::CActionRobotMovement2D::TMotionModelOptions model;
  motion.computeFromOdometry(mrpt::poses::CPose2D(increment), model);
  mrpt::obs::CActionCollection actions;
  actions.insert(motion);
  return actions;
}

void writeActionSensoryFrames(mrpt::serialization::CArchive& out, const std::vector<Step>& steps,
                              const RawlogWriteOptions& options)
{
  Pose2 previous = steps.empty() ? Pose2(0, 0, 0) : steps.front().odometry;
  bool first = true;
  for (const Step& step : steps)
  {
    // The first action moves the robot from the origin to the first odometry pose, so the
    // accumulated increments reproduce the absolute odometry poses exactly.
    const Pose2 increment = first ? step.odometry : between(previous, step.odometry);
    out << odometryAction(increment, step.time);
    mrpt::obs::CSensoryFrame frame;
    if (first && options.scenarioText) frame.insert(scenarioObservation(steps, options));
    if (step.truth) frame.insert(truthObservation(step, options));
    frame.insert(rangeObservation(step, options));
    out << frame;
    previous = step.odometry;
    first = false;
  }
}
}  // namespace

RawlogFormat parseRawlogFormat(const std::string& name)
{
  if (name == "observations") return RawlogFormat::Observations;
  if (name == "sf" || name == "action-sensoryframe") return RawlogFormat::ActionSensoryFrame;
  throw std::invalid_argument("unknown rawlog format '" + name +
                              "' (use 'observations' or 'sf')");
}

void writeRun(const std::string& path, const std::vector<Step>& steps,
              const RawlogWriteOptions& options)
{
  writeFileAtomically(path, [&](const std::string& temporaryPath) {
    mrpt::io::CFileGZOutputStream file;
    std::string error;
    if (!file.open(temporaryPath, options.compressionLevel, error))
      throw std::runtime_error(path + ": cannot be written (" + error + ")");
    auto archive = mrpt::serialization::archiveFrom(file);
    if (options.format == RawlogFormat::Observations)
      writeObservationSequence(archive, steps, options);
    else
      writeActionSensoryFrames(archive, steps, options);
    file.close();
  });
}

}  // namespace sonarslam::io
