#include "map_file.h"

#include <sonarslam/slam/output_files.h>
#include <sonarslam/smooth/landmark_map_json.h>
#include <sonarslam/sonarslam.h>

#include <Eigen/LU>
#include <cmath>

namespace sonarslam::facade
{
std::vector<results::Landmark> toLandmarks(const std::vector<slam::LandmarkRecord>& map)
{
  std::vector<results::Landmark> out;
  out.reserve(map.size());
  for (const auto& r : map)
  {
    results::Landmark l;
    l.id = r.id;
    l.type = r.type == slam::LandmarkType::Point ? results::LandmarkType::Point
                                                 : results::LandmarkType::Line;
    l.params = r.params;
    l.covariance = r.covariance;
    if (r.extent)
      l.extent = std::array<Point2, 2>{Point2(r.extent->a.x(), r.extent->a.y()),
                                       Point2(r.extent->b.x(), r.extent->b.y())};
    l.observations = r.observations;
    out.push_back(l);
  }
  return out;
}

void writeMap(const std::string& path, const std::vector<slam::LandmarkRecord>& map)
{
  try
  {
    slam::writeMapJson(path, map);
  }
  catch (const std::exception& e)
  {
    throw MapFileError(std::string("sonarslam: saveMap: ") + e.what());
  }
}

std::vector<slam::LandmarkRecord> readMap(const std::string& path)
{
  std::vector<smooth::Landmark> file;
  try
  {
    file = smooth::readLandmarkMap(path);
  }
  catch (const std::exception& e)
  {
    throw MapFileError(std::string("sonarslam: loadMap: ") + e.what());
  }
  std::vector<slam::LandmarkRecord> map;
  for (std::size_t k = 0; k < file.size(); ++k)
  {
    const smooth::Landmark& l = file[k];
    const Eigen::Matrix2d& c = l.covariance;
    if (std::abs(c(0, 1) - c(1, 0)) > 1e-9 * (std::abs(c(0, 0)) + std::abs(c(1, 1))) ||
        c(0, 0) <= 0 || c.determinant() <= 0)
      throw MapFileError("sonarslam: loadMap: " + path + ": landmarks[" + std::to_string(k) +
                         "]: the covariance is not symmetric positive definite");
    if (l.type == smooth::LandmarkType::Line && !l.extent)
      throw MapFileError("sonarslam: loadMap: " + path + ": landmarks[" + std::to_string(k) +
                         "]: a line without 'extent'");
    slam::LandmarkRecord r;
    r.id = l.id;
    r.type = l.type == smooth::LandmarkType::Point ? slam::LandmarkType::Point : slam::LandmarkType::Line;
    r.params = l.params;
    r.covariance = l.covariance;
    if (l.extent)
      r.extent = slam::Segment{Eigen::Vector2d((*l.extent)[0].x, (*l.extent)[0].y),
                               Eigen::Vector2d((*l.extent)[1].x, (*l.extent)[1].y)};
    r.observations = l.observations;
    map.push_back(r);
  }
  return map;
}

}  // namespace sonarslam::facade
