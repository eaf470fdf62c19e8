#include <sonarslam/core/atomic_file.h>
#include <sonarslam/results/tum.h>

#include <cmath>
#include <fstream>
#include <iomanip>
#include <optional>
#include <sstream>

namespace sonarslam::results
{
std::string tumLine(const StampedPose& stamped)
{
  std::ostringstream out;
  out << std::setprecision(9) << std::fixed;
  // Rotation about z by phi: q = (0, 0, sin(phi/2), cos(phi/2)).
  const Pose2& pose = stamped.pose;
  out << stamped.time << ' ' << pose.x << ' ' << pose.y << " 0 0 0 " << std::sin(0.5 * pose.phi)
      << ' ' << std::cos(0.5 * pose.phi) << '\n';
  return out.str();
}

namespace
{
/// Parses one line "t x y z qx qy qz qw"; nothing when it is malformed.
std::optional<StampedPose> parseTumLine(const std::string& line)
{
  std::istringstream fields(line);
  double t, x, y, z, qx, qy, qz, qw;
  if (!(fields >> t >> x >> y >> z >> qx >> qy >> qz >> qw)) return std::nullopt;
  // Yaw of a general quaternion (ZYX convention).
  const double yaw = std::atan2(2.0 * (qw * qz + qx * qy), 1.0 - 2.0 * (qy * qy + qz * qz));
  return StampedPose{t, Pose2(x, y, yaw)};
}
}  // namespace

StampedPose asWrittenToTum(const StampedPose& pose) { return *parseTumLine(tumLine(pose)); }

void writeTum(const std::string& path, const std::vector<StampedPose>& trajectory)
{
  std::string text;
  for (const auto& pose : trajectory) text += tumLine(pose);
  writeTextFileAtomically(path, text);
}

std::vector<StampedPose> readTum(const std::string& path)
{
  std::ifstream in(path);
  if (!in) throw FormatError(path + ": cannot open TUM trajectory");
  std::vector<StampedPose> trajectory;
  std::string line;
  for (std::size_t lineNumber = 1; std::getline(in, line); ++lineNumber)
  {
    if (line.empty() || line[0] == '#') continue;
    const auto pose = parseTumLine(line);
    if (!pose)
      throw FormatError(path + ":" + std::to_string(lineNumber) + ": expected 't x y z qx qy qz qw'");
    if (!trajectory.empty() && pose->time < trajectory.back().time)
      throw FormatError(path + ":" + std::to_string(lineNumber) + ": pose " +
                        std::to_string(trajectory.size() + 1) + " is earlier than pose " +
                        std::to_string(trajectory.size()) + " (not in time order)");
    trajectory.push_back(*pose);
  }
  return trajectory;
}

}  // namespace sonarslam::results
