#include "figures/figures.h"

#include <filesystem>

namespace sonarslam::report
{
std::string FigureContext::outputPath(const std::string& file) const
{
  return (std::filesystem::path(folder.path) / file).string();
}

}  // namespace sonarslam::report
