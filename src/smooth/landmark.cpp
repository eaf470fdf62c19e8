#include <sonarslam/core/angle.h>
#include <sonarslam/smooth/landmark.h>

#include <cmath>
#include <stdexcept>

namespace sonarslam::smooth
{
std::string toString(LandmarkType type) { return type == LandmarkType::Point ? "point" : "line"; }

LandmarkType parseLandmarkType(const std::string& word)
{
  if (word == "point") return LandmarkType::Point;
  if (word == "line") return LandmarkType::Line;
  throw std::invalid_argument("landmark type '" + word + "' is neither 'point' nor 'line'");
}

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
