#pragma once
/// features.csv: every feature the detectors found, one row each. Columns: step, time, type
/// (point | line); points: x, y (robot frame), world_x, world_y (odometry frame), cov_xx,
/// cov_xy, cov_yy (robot frame), support (agreeing intersections); lines: rho, alpha (robot
/// frame), world_rho, world_alpha (odometry frame), cov_rho_rho, cov_rho_alpha,
/// cov_alpha_alpha, end_a/end_b (robot frame), world_end_a/b (odometry frame); sensor_id: the
/// bus id of the reading that found a point, or of a line's middle sonar (a motion line's one
/// sonar); line_origin: triplet (three adjacent sonars) or motion (one sonar's readings while
/// the robot moved). Columns that do not apply to a row are empty; numbers have 9 decimals.

#include <sonarslam/core/sonar_scan.h>
#include <sonarslam/detect/features.h>
#include <sonarslam/results/records.h>

#include <array>
#include <string>
#include <vector>

namespace sonarslam::results
{
/// The columns of features.csv, in order.
const std::vector<std::string>& featureColumns();

/// The file's text: one row per feature; `steps[k]` is the step of `features[k]` (it gives the
/// sensors' bus ids).
std::string featuresCsv(const std::vector<detect::StepFeatures>& features,
                        const std::vector<Step>& steps);

/// Writes featuresCsv() atomically; throws std::runtime_error naming the file on failure.
void writeFeaturesCsv(const std::string& path, const std::vector<detect::StepFeatures>& features,
                      const std::vector<Step>& steps);

/// The world-frame (odometry-frame) positions of the features: what the report draws.
struct WorldFeatures
{
  std::vector<Point2> points;                 ///< (world_x, world_y) of the point rows.
  std::vector<std::array<Point2, 2>> lines;   ///< world_end_a to world_end_b of the line rows.
};

/// World-frame features of the detectors' output, as features.csv holds them (9 decimals): what
/// readFeaturesCsv gives for the file writeFeaturesCsv writes.
WorldFeatures worldFeatures(const std::vector<detect::StepFeatures>& features);

/// Reads features.csv: the rows whose type is "point" give points, "line" lines. Throws
/// FormatError naming file, line and column for a missing column, an unknown type or a cell of
/// the row's world columns that is not a number.
WorldFeatures readFeaturesCsv(const std::string& path);

}  // namespace sonarslam::results
