#pragma once
/// From agreeing arc intersections to one point feature: clustering, then the paper's average
/// or a least-squares triangulation over the supporting arcs.

#include <sonarslam/core/pose.h>
#include <sonarslam/core/sonar_arc.h>

#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <vector>

namespace sonarslam::detect
{
/// Indices of the largest set of points that lie within `gate` of one of them (its seed).
/// Ties go to the tighter set (smaller summed distance to the seed). Empty input, empty output.
std::vector<std::size_t> largestCluster(const std::vector<Point2>& points, double gate);

/// A position with its 2x2 covariance (same frame).
struct PositionEstimate
{
  Point2 position;
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();
};

/// The paper's estimate: the mean of the intersections; covariance = their scatter (sample
/// covariance, not divided by n, since all of them share the current reading's error) plus
/// `stdFloor`^2 on the diagonal so that a tight cluster is never taken as exact.
/// Requires at least one point.
PositionEstimate averageOfIntersections(const std::vector<Point2>& points, double stdFloor);

/// The point whose distances to the arcs' centres best match their radii (least squares over
/// every supporting reading, Gauss-Newton from `initial`). Covariance = rangeStd^2 (J^T J)^-1
/// plus `stdFloor`^2 on the diagonal. Empty when fewer than two arcs, or when the geometry
/// leaves the point unobservable (near-parallel radii: J^T J singular).
std::optional<PositionEstimate> triangulateArcs(const std::vector<SonarArc>& arcs,
                                                const Point2& initial, double rangeStd,
                                                double stdFloor);

/// Adds `radialStd`^2 along the direction from `viewpoint` to the estimate (nothing across
/// it): the uncertainty of where on an extended reflector the echo came from, which lies along
/// the line of sight. No change when the estimate sits on the viewpoint.
void addRadialUncertainty(PositionEstimate& estimate, const Point2& viewpoint, double radialStd);

}  // namespace sonarslam::detect
