#pragma once
/// Landmark maps as the EKF (map.json) and the smoother (smoothed_map.json) write them:
///
///     {"landmarks":[{"id":3,"type":"line","params":[rho,alpha],
///                    "covariance":[[a,b],[b,c]],"extent":[[x0,y0],[x1,y1]],"observations":12}]}
///
/// World frame; a line is the set of points p with p.x cos(alpha) + p.y sin(alpha) = rho, and
/// "extent" (lines only) is the part of it that was seen.

#include <sonarslam/core/pose.h>

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace sonarslam::report
{
/// One landmark of a map file, as the report draws and counts it.
struct MapLandmark
{
  enum class Type
  {
    Point,
    Line
  };
  int id = 0;
  Type type = Type::Point;
  std::array<double, 2> params{};                     ///< (x, y) or (rho, alpha).
  std::array<std::array<double, 2>, 2> covariance{};  ///< Of params.
  std::optional<std::array<Point2, 2>> extent;        ///< Lines only.
  int observations = 0;
};

/// Reads a map file. Throws ReportInputError naming the file and the landmark entry for
/// malformed JSON, a missing or mistyped field, an unknown type or a non-finite number.
std::vector<MapLandmark> readMapJson(const std::string& path);

}  // namespace sonarslam::report
