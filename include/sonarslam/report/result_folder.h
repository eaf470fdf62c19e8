#pragma once
/// Everything the report reads from a result folder, and what it found missing.

#include <sonarslam/results/features_csv.h>
#include <sonarslam/results/landmark.h>
#include <sonarslam/results/slam_csv.h>
#include <sonarslam/results/tum.h>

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
  std::vector<results::StampedPose> poses;
};

/// The contents of a result folder written by `sonarslam detect`, `slam` and `smooth`. Every
/// member is empty when its file is absent; `missing` lists those files, so that the report
/// can say which of its parts it had to leave out and why.
struct ResultFolder
{
  std::string path;
  std::vector<Trajectory> trajectories;  ///< Estimates present, in trajectoryFiles() order.
  std::optional<std::vector<results::StampedPose>> groundTruth;
  std::optional<std::vector<results::Landmark>> ekfMap, smoothedMap;
  std::optional<results::InnovationLog> innovations;
  std::optional<std::vector<results::PoseCovariance>> ekfCovariance;
  std::optional<nlohmann::json> metrics, detection;
  std::optional<results::WorldFeatures> features;  ///< features.csv's world-frame features.
  std::vector<std::string> missing;  ///< File names not found, in the order looked for.

  /// The estimate with this key ("ekf", ...), if present.
  const Trajectory* trajectory(const std::string& key) const;
  bool isMissing(const std::string& file) const;
};

/// Records `file` of the folder as missing when `present` is false (for folders assembled in
/// memory, in the order readResultFolder looks for them).
void noteIfMissing(ResultFolder& folder, const std::string& file, bool present);

/// Reads every known file of `folder`. Throws ReportInputError when the folder does not exist,
/// or naming the file and the problem when a present file is malformed (a half-read figure is
/// worse than none: it would be silently wrong).
ResultFolder readResultFolder(const std::string& folder);

}  // namespace sonarslam::report
