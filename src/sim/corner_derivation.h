#pragma once
/// Where faces meet (private to src/sim): the concave corners and convex edges of a world.

#include <sonarslam/sim/world.h>

#include <vector>

namespace sonarslam::sim
{
/// The corners and edges the faces form (concave corners first, then convex edges), as
/// described at World. Each names the faces that meet there.
std::vector<PointReflector> deriveCornersAndEdges(const std::vector<Wall>& faces);

}  // namespace sonarslam::sim
