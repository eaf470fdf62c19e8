#pragma once
/// The two kinds of map landmark the filter keeps.

#include <string>

namespace sonarslam::slam
{
/// Points are (x, y) in the world frame; lines are (rho, alpha): the points p with
/// p.x cos(alpha) + p.y sin(alpha) = rho. Both have two parameters, which is what lets one
/// CKalmanFilterCapable with a fixed feature size hold them both.
enum class LandmarkType
{
  Point,
  Line
};

/// "point" or "line", the words of map.json, associations.csv and innovations.csv.
inline std::string toString(LandmarkType type) { return type == LandmarkType::Point ? "point" : "line"; }

}  // namespace sonarslam::slam
