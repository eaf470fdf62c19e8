#pragma once
/// The one landmark type of sonarslam's results: what the EKF maps, what the smoother refines,
/// what map.json and smoothed_map.json hold and what the report draws.

#include <sonarslam/core/pose.h>

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>

namespace sonarslam::results
{
/// The two feature kinds of sonarslam's maps. Both have two parameters, which is what lets one
/// CKalmanFilterCapable with a fixed feature size hold them both.
enum class LandmarkType
{
  Point,  ///< A point reflector (corner, edge, pole); parameters (x, y) in the world frame (a cylinder's centre).
  Line    ///< A wall; parameters (rho, alpha): the points p with p.x cos(alpha) + p.y sin(alpha) = rho.
};

/// "point" or "line", the words of map.json, associations.csv and innovations.csv.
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
  int observations = 0;                          ///< Sightings that updated or created it.
  /// Points only: the radius of the cylinder (pole, table leg, column) whose centre `params`
  /// is, 0 for a corner, an edge or a thin pole ([slam] point_model). map.json's optional
  /// "radius" (0 when absent).
  double radius = 0;
  /// Lines only: the unit normal pointing to the side the wall was seen from (a face is heard
  /// from its own side only). map.json's optional "facing"; absent: either side.
  std::optional<Point2> facing;
};

}  // namespace sonarslam::results
