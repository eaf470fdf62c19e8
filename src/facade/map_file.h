#pragma once
/// The facade's map: conversions between the filter's landmarks and results::Landmark, and the
/// map.json file (read and written through the file's one codec).

#include <sonarslam/results/landmark.h>
#include <sonarslam/slam/slam_records.h>

#include <string>
#include <vector>

namespace sonarslam::facade
{
std::vector<results::Landmark> toLandmarks(const std::vector<slam::LandmarkRecord>& map);

/// Writes map.json atomically; throws MapFileError naming the file.
void writeMap(const std::string& path, const std::vector<slam::LandmarkRecord>& map);

/// Reads a map.json as the filter's landmarks; throws MapFileError naming the file, the entry
/// and the problem (not JSON, no "landmarks" list, a missing or mistyped field, a duplicate
/// id); SlamRun::startFromMap refuses a covariance that is not positive definite.
std::vector<slam::LandmarkRecord> readMap(const std::string& path);

}  // namespace sonarslam::facade
