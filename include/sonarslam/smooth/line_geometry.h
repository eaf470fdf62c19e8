#pragma once
/// Line landmarks' geometry as the smoother needs it (the landmark type is results::Landmark).

#include <sonarslam/core/pose.h>

#include <Eigen/Core>

namespace sonarslam::smooth
{
/// The line (rho, alpha) written with rho >= 0 and alpha in (-pi, pi]; the same set of points.
Eigen::Vector2d normalisedLine(double rho, double alpha);

/// The foot of the perpendicular from `point` onto the line (rho, alpha).
Point2 projectOntoLine(const Point2& point, double rho, double alpha);

}  // namespace sonarslam::smooth
