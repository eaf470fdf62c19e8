#include <sonarslam/sim/world.h>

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

namespace
{
/// How two faces meeting at a point shape the free space there. `awayA` and `awayB` point from
/// the meeting point along each face. Fronts facing each other enclose a concave corner; fronts
/// turned away from each other leave a convex edge; a straight joint is neither.
std::optional<ReflectorKind> classifyJoint(const Wall& a, const Point2& awayA, const Wall& b,
                                           const Point2& awayB)
{
  const double aLooksAtB = dot(a.frontNormal(), awayB);
  const double bLooksAtA = dot(b.frontNormal(), awayA);
  if (aLooksAtB > kParallel && bLooksAtA > kParallel) return ReflectorKind::ConcaveCorner;
  if (aLooksAtB < -kParallel && bLooksAtA < -kParallel) return ReflectorKind::ConvexEdge;
  return std::nullopt;
}

/// Unit vector from endpoint `end` (0 = from, 1 = to) of `face` along the face.
Point2 awayFromEnd(const Wall& face, int end)
{
  return end == 0 ? face.direction() : face.direction() * -1.0;
}

Point2 endpoint(const Wall& face, int end) { return end == 0 ? face.from : face.to; }

/// True when `p` lies on `face` strictly between its endpoints.
bool onFaceInterior(const Wall& face, const Point2& p)
{
  const double along = dot(p - face.from, face.direction());
  return std::abs(face.signedDistance(p)) < kCoincidence && along > kCoincidence &&
         along < face.length() - kCoincidence;
}
}  // namespace

void World::deriveReflectors()
{
  std::vector<PointReflector> concave, convex;
  auto record = [&](ReflectorKind kind, const Point2& at, std::vector<std::size_t> faces) {
    auto& list = kind == ReflectorKind::ConcaveCorner ? concave : convex;
    for (auto& existing : list)
      if (norm(existing.position - at) < kCoincidence)
      {
        for (auto f : faces)
          if (std::find(existing.faces.begin(), existing.faces.end(), f) == existing.faces.end())
            existing.faces.push_back(f);
        return;
      }
    std::string name;
    for (auto f : faces) name += (name.empty() ? "" : "/") + walls_[f].name;
    list.push_back({kind, name, at, 0.0, std::move(faces)});
  };

  for (std::size_t f = 0; f < walls_.size(); ++f)
    for (int end = 0; end < 2; ++end)
    {
      const Point2 p = endpoint(walls_[f], end);
      const Point2 awayF = awayFromEnd(walls_[f], end);
      struct SharedEnd
      {
        std::size_t face;
        int end;
      };
      std::vector<SharedEnd> sharers;
      std::vector<std::size_t> supports;  // faces that p lies on, between their ends
      for (std::size_t g = 0; g < walls_.size(); ++g)
      {
        if (g == f) continue;
        for (int otherEnd = 0; otherEnd < 2; ++otherEnd)
          if (norm(endpoint(walls_[g], otherEnd) - p) < kCoincidence)
            sharers.push_back({g, otherEnd});
        if (onFaceInterior(walls_[g], p)) supports.push_back(g);
      }

      if (!supports.empty())
      {
        // Face f ends on another face (furniture against a wall): a concave corner on the half
        // of the supporting face that f's front looks at. Any edge here is pressed flat.
        for (auto g : supports)
        {
          Point2 alongG = walls_[g].direction();
          if (dot(walls_[f].frontNormal(), alongG) < 0) alongG = alongG * -1.0;
          if (classifyJoint(walls_[f], awayF, walls_[g], alongG) == ReflectorKind::ConcaveCorner)
            record(ReflectorKind::ConcaveCorner, p, {f, g});
        }
        continue;
      }
      if (sharers.empty())
      {
        record(ReflectorKind::ConvexEdge, p, {f});  // the free end of a wall
        continue;
      }
      for (const auto& other : sharers)
      {
        if (other.face < f) continue;  // classified from the other face already
        if (auto kind = classifyJoint(walls_[f], awayF, walls_[other.face],
                                      awayFromEnd(walls_[other.face], other.end)))
          record(*kind, p, {f, other.face});
      }
    }

  reflectors_ = std::move(concave);
  reflectors_.insert(reflectors_.end(), convex.begin(), convex.end());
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
