#pragma once
/// map.json, smoothed_map.json: landmark maps as the EKF and the smoother write them,
///
///     {"format":"sonarslam-map","version":1,
///      "landmarks":[{"id":3,"type":"line","params":[rho,alpha],
///                    "covariance":[[a,b],[b,c]],"extent":[[x0,y0],[x1,y1]],"observations":12}]}
///
/// "extent" only for lines. Version 1: the map frame is the odometry frame's pose at the run's
/// first step (where the filter starts; a localising run starts its robot at its log's first
/// odometry pose in this frame), points are (x, y) and lines (rho, alpha) in it, in metres and
/// radians. A change of frame or of these meanings is a new version.

#include <sonarslam/results/records.h>

#include <string>
#include <vector>

namespace sonarslam::results
{
/// The "format" and "version" fields of every map file written.
inline constexpr const char* kMapFormat = "sonarslam-map";
inline constexpr int kMapVersion = 1;

/// Writes the landmarks atomically; throws std::runtime_error naming the file on failure.
void writeMapJson(const std::string& path, const std::vector<Landmark>& landmarks);

/// Reads a map file. Throws FormatError naming the file (and the landmark entry) for a missing
/// file, malformed JSON, a version other than kMapVersion (naming the version found) or a
/// wrong format, a missing or mistyped field, an unknown type, a duplicate id or a
/// non-finite number. A file without "version" is read only when it is exactly what
/// sonarslam wrote before versions existed ({"landmarks": [...]}, each entry with id, type,
/// params, covariance, observations and, for lines, extent): those have version 1's frame.
std::vector<Landmark> readMapJson(const std::string& path);

}  // namespace sonarslam::results
