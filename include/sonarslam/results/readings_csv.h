#pragma once
/// readings.csv: every raw reading that updated a landmark in the EKF ([slam] point_updates or
/// line_updates = readings), one row each, in the order of the updates:
///
///   step,time,landmark_id,type,sensor_x,sensor_y,sensor_yaw,range,sigma
///
/// sensor_x, sensor_y, sensor_yaw: the transducer's pose at firing time in the frame of the
/// step's robot pose; range and sigma in metres (sigma the standard deviation the update used).
/// Numbers with 17 significant digits (they read back exactly). Beside associations.csv, which
/// keeps the features; the smoother uses the readings in place of a landmark's features
/// (smooth::useReadingsInPlaceOfFeatures).

#include <sonarslam/results/records.h>

#include <string>
#include <vector>

namespace sonarslam::results
{
std::string readingsHeader();
std::string readingRow(const ReadingUpdate& row);
/// Writes the whole file atomically; throws std::runtime_error naming the file on failure.
void writeReadingsCsv(const std::string& path, const std::vector<ReadingUpdate>& rows);
/// Throws FormatError naming the file, line and column for a wrong header, a field count other
/// than 9, a malformed or non-finite number, a step or landmark id that is not whole, an
/// unknown type, a range that is not positive or a sigma that is not positive.
std::vector<ReadingUpdate> readReadingsCsv(const std::string& path);

/// Relabels the readings of every absorbed landmark with the landmark it ended in (as
/// applyMerges does for the associations).
void applyMerges(std::vector<ReadingUpdate>& readings, const std::vector<LandmarkMerge>& merges);

}  // namespace sonarslam::results
