#pragma once
/// TUM trajectory files: one line `t x y z qx qy qz qw` per pose, as evo and the TUM benchmark
/// tools read them. 2D poses are written with z = 0 and a rotation about z.

#include <sonarslam/core/pose.h>

#include <string>
#include <vector>

namespace sonarslam::io
{
/// A pose at a time (seconds).
struct StampedPose
{
  double time = 0;
  Pose2 pose;
};

/// Writes the trajectory atomically; throws std::runtime_error naming the file on failure.
void writeTum(const std::string& path, const std::vector<StampedPose>& trajectory);

/// Reads a TUM file written by writeTum or any other tool (yaw taken from the quaternion).
/// Throws std::runtime_error naming the file and line for malformed input.
std::vector<StampedPose> readTum(const std::string& path);

}  // namespace sonarslam::io
