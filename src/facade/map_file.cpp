#include "map_file.h"

#include <sonarslam/results/map_json.h>
#include <sonarslam/sonarslam.h>

namespace sonarslam::facade
{
void writeMap(const std::string& path, const std::vector<results::Landmark>& map)
{
  try
  {
    results::writeMapJson(path, map);
  }
  catch (const std::exception& e)
  {
    throw MapFileError(std::string("sonarslam: saveMap: ") + e.what());
  }
}

std::vector<results::Landmark> readMap(const std::string& path)
{
  try
  {
    return results::readMapJson(path);
  }
  catch (const std::exception& e)
  {
    throw MapFileError(std::string("sonarslam: loadMap: ") + e.what());
  }
}

}  // namespace sonarslam::facade
