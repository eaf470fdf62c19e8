#pragma once
/// The run as a 3D scene for MRPT's SceneViewer3D.

#include <sonarslam/report/true_world.h>

#include <string>
#include <vector>

namespace sonarslam::report
{
struct ResultFolder;

/// Writes `path` (a .3Dscene file: a serialised mrpt::opengl::COpenGLScene, gzip-compressed as
/// COpenGLScene::saveToFile writes it) atomically, holding in its main viewport one named object
/// per thing shown: "grid"; "true_walls" and "true_reflectors" when the world is known; per map
/// ("ekf", "smoother"): "<map>_points" (a point cloud), "<map>_point_ellipses" (their 2-sigma
/// ellipses, one set), "<map>_lines" (line extents); "trajectory_<key>" for each trajectory and
/// "trajectory_ground_truth". Parts with no data are not added. Returns the names added, in
/// order. Throws std::runtime_error naming the file when it cannot be written.
std::vector<std::string> writeScene(const std::string& path, const ResultFolder& folder,
                                    const TrueWorld* world);

}  // namespace sonarslam::report
