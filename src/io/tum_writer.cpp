#include <sonarslam/core/atomic_file.h>
#include <sonarslam/io/tum_writer.h>

#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace sonarslam::io
{
void writeTum(const std::string& path, const std::vector<StampedPose>& trajectory)
{
  std::ostringstream out;
  out << std::setprecision(9) << std::fixed;
  for (const auto& [time, pose] : trajectory)
  {
    // Rotation about z by phi: q = (0, 0, sin(phi/2), cos(phi/2)).
    out << time << ' ' << pose.x << ' ' << pose.y << " 0 0 0 " << std::sin(0.5 * pose.phi) << ' '
        << std::cos(0.5 * pose.phi) << '\n';
  }
  writeTextFileAtomically(path, out.str());
}

std::vector<StampedPose> readTum(const std::string& path)
{
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open TUM trajectory");
  std::vector<StampedPose> trajectory;
  std::string line;
  for (std::size_t lineNumber = 1; std::getline(in, line); ++lineNumber)
  {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    double t, x, y, z, qx, qy, qz, qw;
    if (!(fields >> t >> x >> y >> z >> qx >> qy >> qz >> qw))
      throw std::runtime_error(path + ":" + std::to_string(lineNumber) +
                               ": expected 't x y z qx qy qz qw'");
    // Yaw of a general quaternion (ZYX convention).
    const double yaw = std::atan2(2.0 * (qw * qz + qx * qy), 1.0 - 2.0 * (qy * qy + qz * qz));
    trajectory.push_back({t, Pose2(x, y, yaw)});
  }
  return trajectory;
}

}  // namespace sonarslam::io
