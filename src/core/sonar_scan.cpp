#include <sonarslam/core/sonar_scan.h>

#include <algorithm>

namespace sonarslam
{
std::size_t SonarScan::echoCount() const
{
  return static_cast<std::size_t>(
      std::count_if(ranges.begin(), ranges.end(), [](const auto& r) { return r.has_value(); }));
}

}  // namespace sonarslam
