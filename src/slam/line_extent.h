#pragma once
/// The seen part of a wall: a segment on a line landmark, grown as observations arrive.

#include <Eigen/Core>

namespace sonarslam::slam
{
/// A segment by its two end points (world frame).
struct Segment
{
  Eigen::Vector2d a = Eigen::Vector2d::Zero();
  Eigen::Vector2d b = Eigen::Vector2d::Zero();
};

/// The interval [low, high] a segment covers along the direction of the line (rho, alpha),
/// i.e. the coordinates p . (-sin(alpha), cos(alpha)) of its end points.
struct LineInterval
{
  double low = 0, high = 0;
};

LineInterval intervalAlongLine(const Segment& segment, const Eigen::Vector2d& line);

/// The gap between the two segments' intervals along `line` (negative when they overlap).
double gapAlongLine(const Segment& mapExtent, const Segment& observed, const Eigen::Vector2d& line);

/// The segment of `line` covering both intervals (the union of the seen parts), with its end
/// points on the line.
Segment grownExtent(const Segment& mapExtent, const Segment& observed, const Eigen::Vector2d& line);

/// `line` (rho, alpha) written as the same line with the normal nearer `reference`'s: itself
/// when their normals are within 90 degrees, else (-rho, alpha + pi) wrapped. A world line
/// may carry either sign of rho (a line through the map origin flips when its estimate crosses
/// it), so two world lines compare only in the same writing.
Eigen::Vector2d inWritingOf(const Eigen::Vector2d& line, const Eigen::Vector2d& reference);
/// Whether inWritingOf(line, reference) flips `line` (their normals more than 90 degrees apart).
bool writtenOpposite(const Eigen::Vector2d& line, const Eigen::Vector2d& reference);

/// The segment of `line` covering `segment`'s interval, end points on the line.
Segment projectedOntoLine(const Segment& segment, const Eigen::Vector2d& line);

}  // namespace sonarslam::slam
