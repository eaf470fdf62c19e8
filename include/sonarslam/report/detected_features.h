#pragma once
/// The world-frame positions of the detector's features, taken from features.csv.

#include <sonarslam/core/pose.h>

#include <array>
#include <string>
#include <vector>

namespace sonarslam::report
{
class CsvTable;

/// Point features at (world_x, world_y) and line features from (world_x0, world_y0) to
/// (world_x1, world_y1) -- or, as `sonarslam detect` names them, (world_end_a_x, world_end_a_y)
/// to (world_end_b_x, world_end_b_y) -- placed with the odometry pose of their step.
struct DetectedFeatures
{
  std::vector<Point2> points;
  std::vector<std::array<Point2, 2>> lines;
  /// False when features.csv has neither the point nor the line world columns: nothing to draw.
  bool hasWorldColumns = false;
};

/// Picks the world-frame features out of features.csv. A row is a line when its `type` column
/// says "line" (or, without a type column, when its line end-point cells are filled) and a
/// point when it says "point" (or its point cells are filled); rows of other types are skipped.
/// Throws ReportInputError naming file, line and column for a filled cell that is not a number.
DetectedFeatures worldFeatures(const CsvTable& features);

}  // namespace sonarslam::report
