#include <sonarslam/report/input_error.h>
#include <sonarslam/report/result_folder.h>
#include <sonarslam/results/map_json.h>
#include <sonarslam/results/metrics.h>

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
      {"output", "output.tum", "Output pose (EKF corrections at bounded rates)"},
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
/// Errors of the underlying readers (results::readTum throws std::runtime_error) become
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

nlohmann::json readMetrics(const std::string& path) { return results::readMetricsJson(path).document; }
}  // namespace

void noteIfMissing(ResultFolder& folder, const std::string& file, bool present)
{
  if (!present) folder.missing.push_back(file);
}

ResultFolder readResultFolder(const std::string& folderPath)
{
  if (!fs::is_directory(folderPath)) throw ReportInputError(folderPath + ": no such result folder");
  ResultFolder folder;
  folder.path = folderPath;
  for (const auto& source : trajectoryFiles())
    if (auto poses = readIfPresent(folder, source.file, results::readTum))
      folder.trajectories.push_back({source, std::move(*poses)});
  folder.groundTruth = readIfPresent(folder, "ground_truth.tum", results::readTum);
  folder.ekfMap = readIfPresent(folder, "map.json", results::readMapJson);
  folder.smoothedMap = readIfPresent(folder, "smoothed_map.json", results::readMapJson);
  folder.innovations = readIfPresent(folder, "innovations.csv", results::readInnovationsCsv);
  folder.ekfCovariance = readIfPresent(folder, "ekf_covariance.csv", results::readPoseCovarianceCsv);
  folder.metrics = readIfPresent(folder, "metrics.json", readMetrics);
  folder.detection = readIfPresent(folder, "detection.json", readJson);
  folder.features = readIfPresent(folder, "features.csv", results::readFeaturesCsv);
  return folder;
}

}  // namespace sonarslam::report
