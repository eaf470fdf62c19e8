#pragma once
/// map.json: the landmark map file the EKF writes and the smoother reads and writes.
///
///     {"landmarks":[{"id":3,"type":"line","params":[rho,alpha],
///                    "covariance":[[a,b],[b,c]],"extent":[[x0,y0],[x1,y1]],"observations":12}]}
///
/// World frame; "extent" only for lines.

#include <sonarslam/smooth/landmark.h>

#include <string>
#include <vector>

namespace sonarslam::smooth
{
/// Reads a map.json file. Throws std::runtime_error naming the file and the landmark entry
/// for a missing file, malformed JSON, a missing or mistyped field, a duplicate id or a
/// non-finite number.
std::vector<Landmark> readLandmarkMap(const std::string& path);

/// Writes the landmarks as map.json, atomically.
void writeLandmarkMap(const std::string& path, const std::vector<Landmark>& landmarks);

}  // namespace sonarslam::smooth
