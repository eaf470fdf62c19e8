#include <sonarslam/report/input_error.h>
#include <sonarslam/report/result_folder.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

namespace sonarslam::report
{
namespace fs = std::filesystem;

const std::vector<TrajectoryFile>& trajectoryFiles()
{
  static const std::vector<TrajectoryFile> files{
      {"odometry", "odometry.tum", "Odometry"},
      {"ekf", "ekf.tum", "EKF-SLAM"},
      {"smoother", "smoother.tum", "Smoother"},
      {"smoother_oracle", "smoother_oracle.tum", "Smoother (oracle associations)"},
  };
  return files;
}

const Trajectory* ResultFolder::trajectory(const std::string& key) const
{
  for (const auto& t : trajectories)
    if (t.source.key == key) return &t;
  return nullptr;
}

bool ResultFolder::isMissing(const std::string& file) const
{
  return std::find(missing.begin(), missing.end(), file) != missing.end();
}

namespace
{
/// Reads `file` of the folder with `reader` when it exists; records it as missing otherwise.
/// Errors of the underlying readers (io::readTum throws std::runtime_error) become
/// ReportInputError, which already names the file.
template <typename Reader>
auto readIfPresent(ResultFolder& folder, const std::string& file, Reader reader)
    -> std::optional<decltype(reader(std::string()))>
{
  const std::string path = (fs::path(folder.path) / file).string();
  if (!fs::exists(path))
  {
    folder.missing.push_back(file);
    return std::nullopt;
  }
  try
  {
    return reader(path);
  }
  catch (const ReportInputError&)
  {
    throw;
  }
  catch (const std::exception& e)
  {
    throw ReportInputError(e.what());
  }
}

nlohmann::json readJson(const std::string& path)
{
  std::ifstream in(path);
  if (!in) throw ReportInputError(path + ": cannot open");
  try
  {
    nlohmann::json document = nlohmann::json::parse(in);
    if (!document.is_object()) throw ReportInputError(path + ": expected a JSON object");
    return document;
  }
  catch (const nlohmann::json::parse_error& e)
  {
    throw ReportInputError(path + ": not valid JSON: " + e.what());
  }
}

std::vector<io::StampedPose> readTrajectory(const std::string& path)
{
  auto poses = io::readTum(path);
  for (std::size_t k = 1; k < poses.size(); ++k)
    if (poses[k].time < poses[k - 1].time)
      throw ReportInputError(path + ": poses " + std::to_string(k) + " and " +
                             std::to_string(k + 1) + " are not in time order");
  return poses;
}
}  // namespace

ResultFolder readResultFolder(const std::string& folderPath)
{
  if (!fs::is_directory(folderPath)) throw ReportInputError(folderPath + ": no such result folder");
  ResultFolder folder;
  folder.path = folderPath;
  for (const auto& source : trajectoryFiles())
    if (auto poses = readIfPresent(folder, source.file, readTrajectory))
      folder.trajectories.push_back({source, std::move(*poses)});
  folder.groundTruth = readIfPresent(folder, "ground_truth.tum", readTrajectory);
  folder.ekfMap = readIfPresent(folder, "map.json", readMapJson);
  folder.smoothedMap = readIfPresent(folder, "smoothed_map.json", readMapJson);
  folder.innovations = readIfPresent(folder, "innovations.csv", readInnovations);
  folder.ekfCovariance = readIfPresent(folder, "ekf_covariance.csv", readPoseCovariances);
  folder.metrics = readIfPresent(folder, "metrics.json", readJson);
  folder.detection = readIfPresent(folder, "detection.json", readJson);
  folder.features = readIfPresent(folder, "features.csv", CsvTable::read);
  return folder;
}

}  // namespace sonarslam::report
