#include "smooth/run_input.h"

#include <cmath>
#include <stdexcept>

namespace sonarslam::smooth
{
SmootherInput makeSmootherInput(const std::vector<Step>& steps,
                                const std::vector<results::StampedPose>& ekfTrajectory,
                                const std::string& trajectoryName, std::vector<results::Landmark> map,
                                std::vector<results::Association> associations,
                                const slam::OdometryNoiseModel& odometryNoise, double timeTolerance)
{
  if (ekfTrajectory.size() != steps.size())
    throw std::runtime_error(trajectoryName + ": " + std::to_string(ekfTrajectory.size()) +
                             " poses, but the rawlog has " + std::to_string(steps.size()) +
                             " steps (one pose per step expected)");
  SmootherInput input;
  for (std::size_t i = 0; i < steps.size(); ++i)
  {
    if (std::abs(ekfTrajectory[i].time - steps[i].time) > timeTolerance)
      throw std::runtime_error(trajectoryName + ": pose " + std::to_string(i) + " is at t = " +
                               std::to_string(ekfTrajectory[i].time) + " but step " +
                               std::to_string(i) + " is at t = " + std::to_string(steps[i].time));
    input.odometry.push_back(steps[i].odometry);
    input.initialPoses.push_back(ekfTrajectory[i].pose);
  }
  for (std::size_t row = 0; row < associations.size(); ++row)
  {
    const results::Association& a = associations[row];
    if (a.step >= steps.size())
      throw std::runtime_error("association " + std::to_string(row) + ": step " +
                               std::to_string(a.step) + " beyond the " +
                               std::to_string(steps.size()) + " steps of the rawlog");
    if (std::abs(a.time - steps[a.step].time) > timeTolerance)
      throw std::runtime_error("association " + std::to_string(row) + ": time " +
                               std::to_string(a.time) + " is not the time of step " +
                               std::to_string(a.step) + " (" + std::to_string(steps[a.step].time) +
                               "): the associations belong to another run");
  }
  input.landmarks = std::move(map);
  input.associations = std::move(associations);
  input.odometryNoise = odometryNoise;
  return input;
}

void checkReadingSteps(const std::vector<Step>& steps, const std::vector<results::ReadingUpdate>& readings,
                       double timeTolerance)
{
  for (std::size_t row = 0; row < readings.size(); ++row)
  {
    const results::ReadingUpdate& r = readings[row];
    if (r.step >= steps.size())
      throw std::runtime_error("reading " + std::to_string(row) + ": step " + std::to_string(r.step) +
                               " beyond the " + std::to_string(steps.size()) + " steps of the rawlog");
    if (std::abs(r.time - steps[r.step].time) > timeTolerance)
      throw std::runtime_error("reading " + std::to_string(row) + ": time " + std::to_string(r.time) +
                               " is not the time of step " + std::to_string(r.step) + " (" +
                               std::to_string(steps[r.step].time) + "): the readings belong to another run");
  }
}

std::vector<results::StampedPose> stampedTrajectory(const std::vector<Step>& steps,
                                               const std::vector<Pose2>& poses)
{
  if (poses.size() != steps.size())
    throw std::invalid_argument("stampedTrajectory: " + std::to_string(poses.size()) +
                                " poses for " + std::to_string(steps.size()) + " steps");
  std::vector<results::StampedPose> trajectory;
  for (std::size_t i = 0; i < steps.size(); ++i) trajectory.push_back({steps[i].time, poses[i]});
  return trajectory;
}

}  // namespace sonarslam::smooth
