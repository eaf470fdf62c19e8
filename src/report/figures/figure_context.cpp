#include "figures/figures.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

namespace sonarslam::report
{
std::string FigureContext::outputPath(const std::string& file) const
{
  return (std::filesystem::path(folder.path) / file).string();
}

double FigureContext::runStartTime() const
{
  double start = std::numeric_limits<double>::infinity();
  for (const auto& trajectory : folder.trajectories)
    if (!trajectory.poses.empty()) start = std::min(start, trajectory.poses.front().time);
  if (folder.groundTruth && !folder.groundTruth->empty())
    start = std::min(start, folder.groundTruth->front().time);
  if (folder.innovations)
    for (const auto& row : folder.innovations->rows) start = std::min(start, row.time);
  if (folder.ekfCovariance && !folder.ekfCovariance->empty())
    start = std::min(start, folder.ekfCovariance->front().time);
  return std::isfinite(start) ? start : 0.0;
}

}  // namespace sonarslam::report
