#pragma once
/// Map landmarks as the EKF hands them to the smoother and as the smoother hands them back.

#include <sonarslam/core/pose.h>

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <vector>

namespace sonarslam::smooth
{
/// The two feature kinds of sonarslam's maps.
enum class LandmarkType
{
  Point,  ///< A point reflector (corner, edge, pole); parameters (x, y).
  Line    ///< A wall; parameters (rho, alpha): the points p with p.x cos(alpha) + p.y sin(alpha) = rho.
};

/// "point" or "line", the words map.json and associations.csv use.
std::string toString(LandmarkType type);
/// Parses "point" / "line"; throws std::invalid_argument for anything else.
LandmarkType parseLandmarkType(const std::string& word);

/// One landmark of a map in the world frame: its parameters with their covariance, and for a
/// line the segment of it that was seen.
struct Landmark
{
  int id = 0;
  LandmarkType type = LandmarkType::Point;
  Eigen::Vector2d params = Eigen::Vector2d::Zero();  ///< (x, y) or (rho, alpha).
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();
  std::optional<std::array<Point2, 2>> extent;  ///< Lines only: the seen segment's end points.
  int observations = 0;                          ///< How many observations support it.
};

/// The line (rho, alpha) written with rho >= 0 and alpha in (-pi, pi]; the same set of points.
Eigen::Vector2d normalisedLine(double rho, double alpha);

/// The foot of the perpendicular from `point` onto the line (rho, alpha).
Point2 projectOntoLine(const Point2& point, double rho, double alpha);

}  // namespace sonarslam::smooth
