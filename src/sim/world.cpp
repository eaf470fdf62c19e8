#include <sonarslam/sim/world.h>

#include "corner_derivation.h"
#include "plane_geometry.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sonarslam::sim
{
using namespace geometry;

double Wall::length() const { return norm(to - from); }

Point2 Wall::direction() const { return unit(to - from); }

Point2 Wall::frontNormal() const { return leftPerpendicular(direction()); }

double Wall::signedDistance(const Point2& p) const { return dot(p - from, frontNormal()); }

const char* toString(ReflectorKind kind)
{
  switch (kind)
  {
    case ReflectorKind::ConcaveCorner: return "concave_corner";
    case ReflectorKind::ConvexEdge: return "convex_edge";
    case ReflectorKind::Pole: return "pole";
  }
  return "unknown";
}

void World::addPolyline(const std::string& name, const std::vector<Point2>& points, bool closed)
{
  if (points.size() < 2)
    throw std::invalid_argument("wall '" + name + "' needs at least two points");
  const std::size_t faceCount = closed ? points.size() : points.size() - 1;
  std::vector<Wall> faces;
  for (std::size_t i = 0; i < faceCount; ++i)
  {
    Wall face{name + "#" + std::to_string(i), points[i], points[(i + 1) % points.size()]};
    if (face.length() < kCoincidence)
      throw std::invalid_argument("wall '" + name + "' has a zero-length face at point " +
                                  std::to_string(i));
    faces.push_back(face);
  }
  walls_.insert(walls_.end(), faces.begin(), faces.end());
  deriveReflectors();
}

void World::addBox(const Box& box)
{
  if (!(box.length > 0 && box.width > 0))
    throw std::invalid_argument("box '" + box.name + "' must have a positive length and width");
  // Corners listed clockwise, so that the front (left) side of every face points outwards.
  const Point2 alongX{std::cos(box.yaw), std::sin(box.yaw)};
  const Point2 alongY = leftPerpendicular(alongX);
  const double hl = 0.5 * box.length, hw = 0.5 * box.width;
  const std::vector<Point2> clockwise = {box.centre + alongX * hl + alongY * hw,
                                         box.centre + alongX * hl - alongY * hw,
                                         box.centre - alongX * hl - alongY * hw,
                                         box.centre - alongX * hl + alongY * hw};
  boxes_.push_back(box);
  addPolyline(box.name, clockwise, true);
}

void World::addPole(const Pole& pole)
{
  if (!(pole.radius > 0))
    throw std::invalid_argument("pole '" + pole.name + "' must have a positive radius");
  poles_.push_back(pole);
  deriveReflectors();
}

void World::deriveReflectors()
{
  reflectors_ = deriveCornersAndEdges(walls_);
  for (const auto& pole : poles_)
    reflectors_.push_back({ReflectorKind::Pole, pole.name, pole.centre, pole.radius, {}});
}

bool World::pathBlocked(const Point2& a, const Point2& b,
                        const std::vector<std::size_t>& ignoredFaces, std::size_t ignoredPole,
                        double touchTolerance) const
{
  const double pathLength = norm(b - a);
  if (pathLength <= touchTolerance) return false;
  const double lastFree = 1.0 - touchTolerance / pathLength;
  const double firstFree = touchTolerance / pathLength;
  for (std::size_t f = 0; f < walls_.size(); ++f)
  {
    if (std::find(ignoredFaces.begin(), ignoredFaces.end(), f) != ignoredFaces.end()) continue;
    const auto along = segmentIntersection(a, b, walls_[f].from, walls_[f].to);
    if (along && *along > firstFree && *along < lastFree) return true;
  }
  for (std::size_t p = 0; p < poles_.size(); ++p)
    if (p != ignoredPole && distanceToSegment(poles_[p].centre, a, b) < poles_[p].radius)
      return true;
  return false;
}

std::optional<World::RayHit> World::castRay(const Point2& origin, const Point2& direction) const
{
  // Longer than any room: the ray is a segment this long.
  constexpr double kFarAway = 1e4;
  const Point2 far = origin + unit(direction) * kFarAway;
  std::optional<RayHit> nearest;
  for (std::size_t f = 0; f < walls_.size(); ++f)
    if (const auto along = segmentIntersection(origin, far, walls_[f].from, walls_[f].to))
    {
      const double distance = *along * kFarAway;
      if (distance > kCoincidence && (!nearest || distance < nearest->distance))
        nearest = RayHit{distance, f};
    }
  return nearest;
}

}  // namespace sonarslam::sim
