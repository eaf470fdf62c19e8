#include <sonarslam/core/pose.h>

#include <cmath>

namespace sonarslam
{
double planarDistance(const Pose2& a, const Pose2& b) { return std::hypot(b.x - a.x, b.y - a.y); }

}  // namespace sonarslam
