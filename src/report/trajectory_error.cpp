#include <sonarslam/core/angle.h>
#include "report/trajectory_error.h"

#include <algorithm>

namespace sonarslam::report
{
std::optional<Pose2> truthAt(const std::vector<results::StampedPose>& truth, double time)
{
  if (truth.empty() || time < truth.front().time || time > truth.back().time) return std::nullopt;
  // First sample at or after `time`.
  const auto after =
      std::lower_bound(truth.begin(), truth.end(), time,
                       [](const results::StampedPose& sample, double t) { return sample.time < t; });
  if (after->time == time || after == truth.begin()) return after->pose;
  const auto& a = *(after - 1);
  const auto& b = *after;
  const double s = (time - a.time) / (b.time - a.time);
  return Pose2(a.pose.x + s * (b.pose.x - a.pose.x), a.pose.y + s * (b.pose.y - a.pose.y),
               wrapToPi(a.pose.phi + s * angleDifference(b.pose.phi, a.pose.phi)));
}

std::vector<PoseError> trajectoryErrors(const std::vector<results::StampedPose>& estimate,
                                        const std::vector<results::StampedPose>& truth)
{
  std::vector<PoseError> errors;
  for (const auto& [time, pose] : estimate)
    if (const auto reference = truthAt(truth, time))
      errors.push_back({time, pose.x - reference->x, pose.y - reference->y,
                        angleDifference(pose.phi, reference->phi)});
  return errors;
}

}  // namespace sonarslam::report
