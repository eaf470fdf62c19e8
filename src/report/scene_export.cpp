#include <sonarslam/core/atomic_file.h>
#include <sonarslam/report/result_folder.h>
#include "report/scene_export.h"
#include "report/world_to_pixel.h"

#include <mrpt/opengl/CEllipsoid2D.h>
#include <mrpt/opengl/CGridPlaneXY.h>
#include <mrpt/opengl/COpenGLScene.h>
#include <mrpt/opengl/CPointCloud.h>
#include <mrpt/opengl/CSetOfLines.h>
#include <mrpt/opengl/CSetOfObjects.h>

#include <cmath>
#include <stdexcept>

namespace sonarslam::report
{
namespace
{
using namespace mrpt::opengl;
using mrpt::img::TColor;

// Heights above the floor grid, so that coincident layers do not flicker in the viewer.
constexpr double kWorldZ = 0.0, kMapZ = 0.02, kTrajectoryZ = 0.04;

const TColor kWallColour(150, 150, 150), kEkfColour(200, 0, 200), kSmootherColour(255, 140, 0),
    kTruthColour(40, 40, 40);

TColor trajectoryColour(const std::string& key)
{
  if (key == "odometry") return {220, 40, 40};
  if (key == "ekf") return {20, 90, 200};
  if (key == "smoother") return {40, 160, 40};
  if (key == "smoother_oracle") return {0, 160, 160};
  if (key == "output") return {220, 190, 0};
  return kTruthColour;
}

template <typename T>
typename T::Ptr named(typename T::Ptr object, const std::string& name, const TColor& colour)
{
  object->setName(name);
  object->setColor_u8(colour);
  return object;
}

CGridPlaneXY::Ptr floorGrid(const ResultFolder& folder, const TrueWorld* world)
{
  Bounds bounds;
  if (world)
    for (const auto& wall : world->walls)
    {
      bounds.include(wall.from.x, wall.from.y);
      bounds.include(wall.to.x, wall.to.y);
    }
  for (const auto& trajectory : folder.trajectories)
    for (const auto& sample : trajectory.poses) bounds.include(sample.pose.x, sample.pose.y);
  const Bounds b = bounds.padded(0.1, 2.0);
  auto grid = CGridPlaneXY::Create(std::floor(b.xMin), std::ceil(b.xMax), std::floor(b.yMin),
                                   std::ceil(b.yMax), 0.0, 1.0);
  return named<CGridPlaneXY>(grid, "grid", TColor(200, 200, 200));
}

void addWorld(COpenGLScene& scene, const TrueWorld& world, std::vector<std::string>& names)
{
  if (!world.walls.empty())
  {
    auto walls = named<CSetOfLines>(CSetOfLines::Create(), "true_walls", kWallColour);
    walls->setLineWidth(3);
    for (const auto& w : world.walls)
      walls->appendLine(w.from.x, w.from.y, kWorldZ, w.to.x, w.to.y, kWorldZ);
    scene.insert(walls);
    names.push_back("true_walls");
  }
  if (!world.reflectors.empty())
  {
    auto reflectors = named<CPointCloud>(CPointCloud::Create(), "true_reflectors", kWallColour);
    reflectors->setPointSize(10);
    for (const auto& p : world.reflectors) reflectors->insertPoint(p.x, p.y, kWorldZ);
    scene.insert(reflectors);
    names.push_back("true_reflectors");
  }
}

void addMap(COpenGLScene& scene, const std::vector<results::Landmark>& map, const std::string& prefix,
            const TColor& colour, std::vector<std::string>& names)
{
  auto points = named<CPointCloud>(CPointCloud::Create(), prefix + "_points", colour);
  points->setPointSize(7);
  auto ellipses = named<CSetOfObjects>(CSetOfObjects::Create(), prefix + "_point_ellipses", colour);
  auto lines = named<CSetOfLines>(CSetOfLines::Create(), prefix + "_lines", colour);
  lines->setLineWidth(2);
  for (const auto& landmark : map)
  {
    if (landmark.type == results::LandmarkType::Point)
    {
      const double x = landmark.params[0], y = landmark.params[1];
      points->insertPoint(x, y, kMapZ);
      auto ellipse = CEllipsoid2D::Create();
      mrpt::math::CMatrixDouble22 covariance;
      for (int r = 0; r < 2; ++r)
        for (int c = 0; c < 2; ++c) covariance(r, c) = landmark.covariance(r, c);
      ellipse->setCovMatrix(covariance);
      ellipse->setQuantiles(2.0f);  // the 2-sigma ellipse, as on map.png
      ellipse->setLocation(x, y, kMapZ);
      ellipse->setColor_u8(colour);
      ellipses->insert(ellipse);
    }
    else if (landmark.extent)
    {
      const auto& [a, b] = *landmark.extent;
      lines->appendLine(a.x, a.y, kMapZ, b.x, b.y, kMapZ);
    }
  }
  if (points->size() > 0)
  {
    scene.insert(points);
    scene.insert(ellipses);
    names.push_back(prefix + "_points");
    names.push_back(prefix + "_point_ellipses");
  }
  if (lines->size() > 0)
  {
    scene.insert(lines);
    names.push_back(prefix + "_lines");
  }
}

void addTrajectory(COpenGLScene& scene, const std::vector<results::StampedPose>& poses,
                   const std::string& key, std::vector<std::string>& names)
{
  if (poses.size() < 2) return;
  const std::string name = "trajectory_" + key;
  auto strip = named<CSetOfLines>(CSetOfLines::Create(), name, trajectoryColour(key));
  strip->setLineWidth(2);
  for (std::size_t k = 1; k < poses.size(); ++k)
    strip->appendLine(poses[k - 1].pose.x, poses[k - 1].pose.y, kTrajectoryZ, poses[k].pose.x,
                      poses[k].pose.y, kTrajectoryZ);
  scene.insert(strip);
  names.push_back(name);
}
}  // namespace

std::vector<std::string> writeScene(const std::string& path, const ResultFolder& folder,
                                    const TrueWorld* world)
{
  COpenGLScene scene;
  std::vector<std::string> names{"grid"};
  scene.insert(floorGrid(folder, world));
  if (world) addWorld(scene, *world, names);
  if (folder.ekfMap) addMap(scene, *folder.ekfMap, "ekf", kEkfColour, names);
  if (folder.smoothedMap) addMap(scene, *folder.smoothedMap, "smoother", kSmootherColour, names);
  for (const auto& trajectory : folder.trajectories)
    addTrajectory(scene, trajectory.poses, trajectory.source.key, names);
  if (folder.groundTruth) addTrajectory(scene, *folder.groundTruth, "ground_truth", names);
  writeFileAtomically(path, [&](const std::string& temporaryPath) {
    if (!scene.saveToFile(temporaryPath))
      throw std::runtime_error(path + ": cannot write the 3D scene");
  });
  return names;
}

}  // namespace sonarslam::report
