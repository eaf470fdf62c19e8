#pragma once
/// Everything the report reads from a result folder, and what it found missing.

#include <sonarslam/io/tum_writer.h>
#include <sonarslam/report/csv_table.h>
#include <sonarslam/report/innovations_csv.h>
#include <sonarslam/report/map_json.h>
#include <sonarslam/report/pose_covariance_csv.h>

#include <nlohmann/json.hpp>

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace sonarslam::report
{
/// One trajectory file of a result folder and how the report names it.
struct TrajectoryFile
{
  std::string key;    ///< "odometry", "ekf", ... as metrics.json names the estimators.
  std::string file;   ///< "odometry.tum", ...
  std::string label;  ///< "Odometry", "EKF-SLAM", ... for legends and tables.
};

/// The trajectory files a result folder may hold, in the order they are drawn.
const std::vector<TrajectoryFile>& trajectoryFiles();

/// A labelled trajectory read from a result folder.
struct Trajectory
{
  TrajectoryFile source;
  std::vector<io::StampedPose> poses;
};

/// The contents of a result folder written by `sonarslam detect`, `slam` and `smooth`. Every
/// member is empty when its file is absent; `missing` lists those files, so that the report
/// can say which of its parts it had to leave out and why.
struct ResultFolder
{
  std::string path;
  std::vector<Trajectory> trajectories;  ///< Estimates present, in trajectoryFiles() order.
  std::optional<std::vector<io::StampedPose>> groundTruth;
  std::optional<std::vector<MapLandmark>> ekfMap, smoothedMap;
  std::optional<InnovationLog> innovations;
  std::optional<std::vector<PoseCovarianceRow>> ekfCovariance;
  std::optional<nlohmann::json> metrics, detection;
  std::optional<CsvTable> features;
  std::vector<std::string> missing;  ///< File names not found, in the order looked for.

  /// The estimate with this key ("ekf", ...), if present.
  const Trajectory* trajectory(const std::string& key) const;
  bool isMissing(const std::string& file) const;
};

/// Reads every known file of `folder`. Throws ReportInputError when the folder does not exist,
/// or naming the file and the problem when a present file is malformed (a half-read figure is
/// worse than none: it would be silently wrong).
ResultFolder readResultFolder(const std::string& folder);

}  // namespace sonarslam::report
