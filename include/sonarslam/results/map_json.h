#pragma once
/// map.json, smoothed_map.json: landmark maps as the EKF and the smoother write them,
///
///     {"landmarks":[{"id":3,"type":"line","params":[rho,alpha],
///                    "covariance":[[a,b],[b,c]],"extent":[[x0,y0],[x1,y1]],"observations":12}]}
///
/// World frame; "extent" only for lines.

#include <sonarslam/results/records.h>

#include <string>
#include <vector>

namespace sonarslam::results
{
/// Writes the landmarks atomically; throws std::runtime_error naming the file on failure.
void writeMapJson(const std::string& path, const std::vector<Landmark>& landmarks);

/// Reads a map file. Throws FormatError naming the file and the landmark entry for a missing
/// file, malformed JSON, a missing or mistyped field, an unknown type, a duplicate id or a
/// non-finite number.
std::vector<Landmark> readMapJson(const std::string& path);

}  // namespace sonarslam::results
