#pragma once
/// Errors of an estimated trajectory against the true one, over time.

#include <sonarslam/results/tum.h>

#include <optional>
#include <vector>

namespace sonarslam::report
{
/// The error estimate - truth of one pose: position in metres, heading in radians (wrapped).
struct PoseError
{
  double time = 0;
  double dx = 0, dy = 0, dtheta = 0;
};

/// The true pose at `time`, linearly interpolated between the two truth samples around it (the
/// heading along the shorter arc); nothing outside the truth's time span. `truth` must be in
/// time order.
std::optional<Pose2> truthAt(const std::vector<results::StampedPose>& truth, double time);

/// The error of every estimated pose that falls within the truth's time span.
std::vector<PoseError> trajectoryErrors(const std::vector<results::StampedPose>& estimate,
                                        const std::vector<results::StampedPose>& truth);

}  // namespace sonarslam::report
