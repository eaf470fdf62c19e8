#include "slam/line_extent.h"

#include <sonarslam/core/angle.h>

#include <algorithm>
#include <cmath>

namespace sonarslam::slam
{
namespace
{
Eigen::Vector2d normal(const Eigen::Vector2d& line)
{
  return {std::cos(line.y()), std::sin(line.y())};
}
Eigen::Vector2d direction(const Eigen::Vector2d& line)
{
  return {-std::sin(line.y()), std::cos(line.y())};
}
Segment segmentFromInterval(const LineInterval& interval, const Eigen::Vector2d& line)
{
  const Eigen::Vector2d foot = line.x() * normal(line);
  return {foot + interval.low * direction(line), foot + interval.high * direction(line)};
}
}  // namespace

LineInterval intervalAlongLine(const Segment& segment, const Eigen::Vector2d& line)
{
  const double ta = segment.a.dot(direction(line)), tb = segment.b.dot(direction(line));
  return {std::min(ta, tb), std::max(ta, tb)};
}

double gapAlongLine(const Segment& mapExtent, const Segment& observed, const Eigen::Vector2d& line)
{
  const LineInterval m = intervalAlongLine(mapExtent, line), o = intervalAlongLine(observed, line);
  return std::max(m.low, o.low) - std::min(m.high, o.high);
}

Segment grownExtent(const Segment& mapExtent, const Segment& observed, const Eigen::Vector2d& line)
{
  const LineInterval m = intervalAlongLine(mapExtent, line), o = intervalAlongLine(observed, line);
  return segmentFromInterval({std::min(m.low, o.low), std::max(m.high, o.high)}, line);
}

Segment projectedOntoLine(const Segment& segment, const Eigen::Vector2d& line)
{
  return segmentFromInterval(intervalAlongLine(segment, line), line);
}

bool writtenOpposite(const Eigen::Vector2d& line, const Eigen::Vector2d& reference)
{
  return std::abs(angleDifference(line.y(), reference.y())) > kPi / 2;
}

Eigen::Vector2d inWritingOf(const Eigen::Vector2d& line, const Eigen::Vector2d& reference)
{
  if (!writtenOpposite(line, reference)) return line;
  return {-line.x(), wrapToPi(line.y() + kPi)};
}

}  // namespace sonarslam::slam
