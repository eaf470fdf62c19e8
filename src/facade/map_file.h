#pragma once
/// The facade's map.json: the results module's one codec (results/map_json.h), its errors as
/// the facade's MapFileError.

#include <sonarslam/results/landmark.h>

#include <string>
#include <vector>

namespace sonarslam::facade
{
/// Writes map.json atomically; throws MapFileError naming the file.
void writeMap(const std::string& path, const std::vector<results::Landmark>& map);

/// Reads a map.json; throws MapFileError naming the file, the entry and the problem (not JSON,
/// no "landmarks" list, a missing or mistyped field, a duplicate id); SlamRun::startFromMap
/// refuses a covariance that is not positive definite.
std::vector<results::Landmark> readMap(const std::string& path);

}  // namespace sonarslam::facade
