#include "test_steps.h"

#include <sonarslam/core/angle.h>

#include <filesystem>
#include <unistd.h>

namespace sonarslam::test_support
{
std::vector<Step> straightRun(std::size_t count)
{
  std::vector<SonarSensor> sensors;
  for (int i = 0; i < 4; ++i)
    sensors.push_back({i, Pose2(0.1 * std::cos(i * kPi / 2), 0.1 * std::sin(i * kPi / 2),
                                i * kPi / 2)});
  auto ring = std::make_shared<const SonarRing>(sensors, degToRad(22.5), 0.15, 5.0);
  std::vector<Step> steps;
  for (std::size_t k = 0; k < count; ++k)
  {
    Step s;
    s.index = k;
    s.time = 1000.0 + 0.1 * k;
    s.odometry = Pose2(0.1 * k, 0.0, 0.01 * k);
    s.truth = Pose2(0.1 * k + 0.01, -0.02, 0.01 * k - 0.001);
    s.scan.ring = ring;
    s.scan.ranges = {1.0 + 0.01 * k, std::nullopt, 2.5, 0.75};
    steps.push_back(s);
  }
  return steps;
}

std::string temporaryPath(const std::string& name)
{
  const auto folder = std::filesystem::temp_directory_path() /
                      ("sonarslam_io_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(folder);
  return (folder / name).string();
}

}  // namespace sonarslam::test_support
