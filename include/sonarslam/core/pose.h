#pragma once
/// 2D poses and points: MRPT's lightweight plain types, so that headers stay cheap to include.

#include <mrpt/math/TPoint2D.h>
#include <mrpt/math/TPose2D.h>

namespace sonarslam
{
using Pose2 = mrpt::math::TPose2D;    ///< (x, y, phi): metres and radians.
using Point2 = mrpt::math::TPoint2D;  ///< (x, y) in metres.

/// Pose of `local` (given in the frame of `base`) in the frame `base` is given in: base (+) local.
inline Pose2 compose(const Pose2& base, const Pose2& local) { return base + local; }

/// Pose of `b` seen from `a`: (-a) (+) b, the odometry increment from a to b.
inline Pose2 between(const Pose2& a, const Pose2& b) { return b - a; }

/// Euclidean distance between the positions of two poses.
double planarDistance(const Pose2& a, const Pose2& b);

}  // namespace sonarslam
