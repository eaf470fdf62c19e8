#include <sonarslam/results/landmark.h>

#include <stdexcept>

namespace sonarslam::results
{
std::string toString(LandmarkType type) { return type == LandmarkType::Point ? "point" : "line"; }

LandmarkType parseLandmarkType(const std::string& word)
{
  if (word == "point") return LandmarkType::Point;
  if (word == "line") return LandmarkType::Line;
  throw std::invalid_argument("landmark type '" + word + "' is neither 'point' nor 'line'");
}

}  // namespace sonarslam::results
