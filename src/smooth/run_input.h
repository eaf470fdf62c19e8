#pragma once
/// Assembling the smoother's input from a run and the EKF's output files.

#include <sonarslam/core/sonar_scan.h>
#include <sonarslam/results/tum.h>
#include <sonarslam/smooth/smoother.h>

#include <string>
#include <vector>

namespace sonarslam::smooth
{
/// Pairs the steps of a run (their odometry and times) with the EKF's trajectory (one pose per
/// step at the step's time, as ekf.tum holds it), map and associations. `trajectoryName`
/// names the trajectory's file in errors. Throws std::runtime_error when the trajectory does
/// not have one pose per step, a time differs from its step's by more than `timeTolerance`
/// seconds, or an association's time is not its step's.
SmootherInput makeSmootherInput(const std::vector<Step>& steps,
                                const std::vector<results::StampedPose>& ekfTrajectory,
                                const std::string& trajectoryName, std::vector<results::Landmark> map,
                                std::vector<results::Association> associations,
                                const slam::OdometryNoiseModel& odometryNoise,
                                double timeTolerance = 1e-3);

/// Throws std::runtime_error when a reading's step is beyond `steps` or its time is not its
/// step's (by more than `timeTolerance` seconds): readings of another run.
void checkReadingSteps(const std::vector<Step>& steps, const std::vector<results::ReadingUpdate>& readings,
                       double timeTolerance = 1e-3);

/// The smoothed poses stamped with the times of the steps.
std::vector<results::StampedPose> stampedTrajectory(const std::vector<Step>& steps,
                                               const std::vector<Pose2>& poses);

}  // namespace sonarslam::smooth
