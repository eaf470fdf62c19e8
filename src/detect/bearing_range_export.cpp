#include <sonarslam/core/atomic_file.h>
#include <sonarslam/detect/bearing_range_export.h>
#include <sonarslam/detect/observation_processors.h>

#include <mrpt/io/CFileGZOutputStream.h>
#include <mrpt/obs/CActionCollection.h>
#include <mrpt/obs/CActionRobotMovement2D.h>
#include <mrpt/obs/CObservationBearingRange.h>
#include <mrpt/obs/CSensoryFrame.h>
#include <mrpt/serialization/CArchive.h>

#include <stdexcept>

namespace sonarslam::detect
{
namespace
{
mrpt::obs::CActionCollection odometryAction(const Pose2& increment, double time)
{
  mrpt::obs::CActionRobotMovement2D motion;
  motion.timestamp = mrpt::Clock::fromDouble(time);
  motion.computeFromOdometry(mrpt::poses::CPose2D(increment),
                             mrpt::obs::CActionRobotMovement2D::TMotionModelOptions());
  mrpt::obs::CActionCollection actions;
  actions.insert(motion);
  return actions;
}
}  // namespace

void writeBearingRangeRawlog(const std::string& path, const std::vector<Step>& steps,
                             const std::vector<StepFeatures>& features,
                             const std::string& sensorLabel)
{
  if (features.size() != steps.size())
    throw std::invalid_argument("bearing-range export: " + std::to_string(features.size()) +
                                " feature sets for " + std::to_string(steps.size()) + " steps");
  for (std::size_t k = 0; k < steps.size(); ++k)
    if (features[k].step != steps[k].index)
      throw std::invalid_argument("bearing-range export: features of step " +
                                  std::to_string(features[k].step) + " given for step " +
                                  std::to_string(steps[k].index));
  writeFileAtomically(path, [&](const std::string& temporaryPath) {
    mrpt::io::CFileGZOutputStream file;
    std::string error;
    if (!file.open(temporaryPath, 9, error))
      throw std::runtime_error(path + ": cannot be written (" + error + ")");
    auto archive = mrpt::serialization::archiveFrom(file);
    Pose2 previous(0, 0, 0);
    for (std::size_t k = 0; k < steps.size(); ++k)
    {
      const Step& step = steps[k];
      archive << odometryAction(between(previous, step.odometry), step.time);
      previous = step.odometry;
      const double maxRange = step.scan.ring ? step.scan.ring->maxRange() : 0.0;
      mrpt::obs::CSensoryFrame frame;
      frame.insert(toBearingRange(features[k].points, sensorLabel, step.time, maxRange));
      archive << frame;
    }
    file.close();
  });
}

}  // namespace sonarslam::detect
