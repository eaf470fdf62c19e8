#pragma once
/// TUM trajectory files: one line `t x y z qx qy qz qw` per pose, as evo and the TUM benchmark
/// tools read them. 2D poses are written with z = 0 and a rotation about z, 9 decimals.

#include <sonarslam/results/records.h>

#include <string>
#include <vector>

namespace sonarslam::results
{
/// One line of a TUM file (with its newline).
std::string tumLine(const StampedPose& pose);

/// The pose as readTum reads back its tumLine (9 decimals, the yaw through the quaternion): what
/// a reader of the file sees, for consumers in memory that must see the same.
StampedPose asWrittenToTum(const StampedPose& pose);

/// Writes the trajectory atomically; throws std::runtime_error naming the file on failure.
void writeTum(const std::string& path, const std::vector<StampedPose>& trajectory);

/// Reads a TUM file written by writeTum or any other tool (yaw taken from the quaternion).
/// Throws FormatError naming the file and line for a malformed line or poses out of time order.
std::vector<StampedPose> readTum(const std::string& path);

}  // namespace sonarslam::results
