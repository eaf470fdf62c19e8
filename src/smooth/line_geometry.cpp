#include <sonarslam/core/angle.h>
#include <sonarslam/smooth/line_geometry.h>

#include <cmath>

namespace sonarslam::smooth
{
Eigen::Vector2d normalisedLine(double rho, double alpha)
{
  if (rho < 0) return {-rho, wrapToPi(alpha + kPi)};
  return {rho, wrapToPi(alpha)};
}

Point2 projectOntoLine(const Point2& point, double rho, double alpha)
{
  const double c = std::cos(alpha), s = std::sin(alpha);
  const double offset = point.x * c + point.y * s - rho;  // signed distance to the line
  return {point.x - offset * c, point.y - offset * s};
}

}  // namespace sonarslam::smooth
