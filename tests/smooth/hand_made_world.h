#pragma once
// A tiny hand-made world for the smoother's tests: a rectangular room with point reflectors,
// a square loop driven in it, and exact (noise-free) measurements of what each pose sees.

#include <sonarslam/core/angle.h>
#include <sonarslam/core/measurement_models.h>
#include <sonarslam/results/records.h>
#include <sonarslam/results/slam_csv.h>
#include <sonarslam/smooth/oracle_association.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace sonarslam::smooth::testing
{
/// Room [-1, 5] x [-1, 3] (four walls) with three point reflectors inside.
inline TrueFeatures handMadeRoom()
{
  TrueFeatures world;
  const Point2 a{-1, -1}, b{5, -1}, c{5, 3}, d{-1, 3};
  world.walls = {{a, b}, {b, c}, {c, d}, {d, a}};
  world.pointReflectors = {{1.0, 1.0}, {3.0, 1.2}, {2.0, 2.5}};
  return world;
}

/// A square loop of side 2 m from (0, 0) to (2, 0), (2, 2), (0, 2) and back, 0.5 m per step,
/// turning 90 degrees on the spot at each corner; ends where it started (a loop closure).
inline std::vector<Pose2> squareLoop()
{
  std::vector<Pose2> poses;
  Pose2 pose{0, 0, 0};
  for (int side = 0; side < 4; ++side)
  {
    for (int i = 0; i < 4; ++i)
    {
      poses.push_back(pose);
      pose.x += 0.5 * std::cos(pose.phi);
      pose.y += 0.5 * std::sin(pose.phi);
    }
    poses.push_back(pose);
    pose.phi = wrapToPi(pose.phi + kPi / 2);
  }
  poses.push_back(pose);
  return poses;
}

/// What the robot at `pose` measures of reflector `p`: its position in the robot frame.
inline Eigen::Vector2d pointInRobotFrame(const Pose2& pose, const Point2& p)
{
  const double c = std::cos(pose.phi), s = std::sin(pose.phi);
  const double dx = p.x - pose.x, dy = p.y - pose.y;
  return {c * dx + s * dy, -s * dx + c * dy};
}

/// What the robot at `pose` measures of a wall: (rho >= 0, alpha) in the robot frame.
inline Eigen::Vector2d wallInRobotFrame(const Pose2& pose, const std::array<Point2, 2>& wall)
{
  const double normal = std::atan2(wall[1].x - wall[0].x, -(wall[1].y - wall[0].y));
  const double rho = wall[0].x * std::cos(normal) + wall[0].y * std::sin(normal) -
                     pose.x * std::cos(normal) - pose.y * std::sin(normal);
  return rho >= 0 ? Eigen::Vector2d(rho, wrapToPi(normal - pose.phi))
                  : Eigen::Vector2d(-rho, wrapToPi(normal + kPi - pose.phi));
}

/// Exact observations of every reflector within 3 m and of every wall, from every pose; the
/// landmark id is the true one (reflector index, then 100 + wall index).
inline std::vector<results::Association> exactObservations(const std::vector<Pose2>& poses,
                                                  const TrueFeatures& world)
{
  std::vector<results::Association> rows;
  for (std::size_t step = 0; step < poses.size(); ++step)
  {
    for (std::size_t i = 0; i < world.pointReflectors.size(); ++i)
    {
      const Eigen::Vector2d z = pointInRobotFrame(poses[step], world.pointReflectors[i]);
      if (z.norm() > 3.0) continue;
      results::Association a;
      a.step = step;
      a.landmarkId = static_cast<int>(i);
      a.type = results::LandmarkType::Point;
      a.measurement = z;
      a.covariance << 0.0004, 0.0001, 0.0001, 0.0009;
      rows.push_back(a);
    }
    for (std::size_t w = 0; w < world.walls.size(); ++w)
    {
      results::Association a;
      a.step = step;
      a.landmarkId = 100 + static_cast<int>(w);
      a.type = results::LandmarkType::Line;
      a.measurement = wallInRobotFrame(poses[step], world.walls[w]);
      a.covariance << 0.0004, 0.00002, 0.00002, 0.0003;
      rows.push_back(a);
    }
  }
  return rows;
}

/// Four transducers on the ring: ahead, left, behind, right, 0.2 m from the centre.
inline const std::vector<Pose2>& ringMounts()
{
  static const std::vector<Pose2> mounts{
      {0.2, 0, 0}, {0, 0.2, kPi / 2}, {-0.2, 0, kPi}, {0, -0.2, -kPi / 2}};
  return mounts;
}

/// The walls of `world` as (rho, alpha) landmarks 100 + index, each off by (0.1, 0.05).
inline std::vector<results::Landmark> wallLandmarksOff(const TrueFeatures& world)
{
  std::vector<results::Landmark> walls;
  for (std::size_t w = 0; w < world.walls.size(); ++w)
  {
    results::Landmark line;
    line.id = 100 + static_cast<int>(w);
    line.type = results::LandmarkType::Line;
    line.params = wallInRobotFrame({0, 0, 0}, world.walls[w]) + Eigen::Vector2d(0.1, 0.05);
    walls.push_back(line);
  }
  return walls;
}

/// Every reading of a wall the ring hears from every pose of `truth` (a wall within 30 degrees
/// of a transducer's axis along its normal), read as (1 + k) times the true perpendicular
/// range, exactly (models::observeWallRange, the EKF's model).
inline std::vector<results::ReadingUpdate> exactWallReadings(const std::vector<Pose2>& truth,
                                                      const TrueFeatures& world, double k, double sigma)
{
  std::vector<results::ReadingUpdate> readings;
  for (std::size_t step = 0; step < truth.size(); ++step)
    for (const Pose2& mount : ringMounts())
      for (std::size_t w = 0; w < world.walls.size(); ++w)
      {
        const Eigen::Vector2d line = wallInRobotFrame({0, 0, 0}, world.walls[w]);  // world frame
        const Eigen::Vector3d robot(truth[step].x, truth[step].y, truth[step].phi);
        const Eigen::Vector2d s = models::transducerPosition<double>(robot, Eigen::Vector2d(mount.x, mount.y));
        const double towards = s.x() * std::cos(line[1]) + s.y() * std::sin(line[1]) < line[0]
                                   ? line[1]
                                   : line[1] + kPi;
        if (std::abs(angleDifference(towards, truth[step].phi + mount.phi)) > kPi / 6) continue;
        results::ReadingUpdate r;
        r.step = step;
        r.landmarkId = 100 + static_cast<int>(w);
        r.type = results::LandmarkType::Line;
        r.transducer = mount;
        r.range = models::observeWallRange<double>(robot, line, Eigen::Vector2d(mount.x, mount.y)) * (1 + k);
        r.sigma = sigma;
        readings.push_back(r);
      }
  return readings;
}

/// Largest position error of `estimate` against `truth` (pose by pose).
inline double worstPositionError(const std::vector<Pose2>& estimate, const std::vector<Pose2>& truth)
{
  double worst = 0;
  for (std::size_t i = 0; i < truth.size(); ++i)
    worst = std::max(worst, std::hypot(estimate[i].x - truth[i].x, estimate[i].y - truth[i].y));
  return worst;
}

}  // namespace sonarslam::smooth::testing
