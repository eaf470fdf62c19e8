#include "map_file.h"

#include <sonarslam/slam/output_files.h>
#include <sonarslam/sonarslam.h>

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
  try
  {
    return slam::readMapJson(path);
  }
  catch (const std::exception& e)
  {
    throw MapFileError(std::string("sonarslam: loadMap: ") + e.what());
  }
}

}  // namespace sonarslam::facade
