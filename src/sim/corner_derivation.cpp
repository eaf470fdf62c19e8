#include "corner_derivation.h"

#include "plane_geometry.h"

#include <algorithm>
#include <optional>

namespace sonarslam::sim
{
using namespace geometry;

namespace
{
/// One end of a face: the point, and the unit vector from it along the face.
struct FaceEnd
{
  std::size_t face;
  Point2 at;
  Point2 away;
};

FaceEnd endOf(const std::vector<Wall>& faces, std::size_t face, int end)
{
  const Wall& wall = faces[face];
  return end == 0 ? FaceEnd{face, wall.from, wall.direction()}
                  : FaceEnd{face, wall.to, wall.direction() * -1.0};
}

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

/// True when `p` lies on `face` strictly between its endpoints.
bool onFaceInterior(const Wall& face, const Point2& p)
{
  const double along = dot(p - face.from, face.direction());
  return std::abs(face.signedDistance(p)) < kCoincidence && along > kCoincidence &&
         along < face.length() - kCoincidence;
}

/// Collects reflectors, merging those found twice at one point (three faces meeting).
class ReflectorList
{
 public:
  explicit ReflectorList(const std::vector<Wall>& faces) : faces_(faces) {}

  void add(ReflectorKind kind, const Point2& at, const std::vector<std::size_t>& faces)
  {
    auto& list = kind == ReflectorKind::ConcaveCorner ? concave_ : convex_;
    for (auto& existing : list)
      if (norm(existing.position - at) < kCoincidence)
      {
        for (auto f : faces)
          if (std::find(existing.faces.begin(), existing.faces.end(), f) == existing.faces.end())
            existing.faces.push_back(f);
        return;
      }
    std::string name;
    for (auto f : faces) name += (name.empty() ? "" : "/") + faces_[f].name;
    list.push_back({kind, name, at, 0.0, faces});
  }

  std::vector<PointReflector> concaveThenConvex() const
  {
    std::vector<PointReflector> all = concave_;
    all.insert(all.end(), convex_.begin(), convex_.end());
    return all;
  }

 private:
  const std::vector<Wall>& faces_;
  std::vector<PointReflector> concave_, convex_;
};

/// Face `end.face` ends on the inside of `support` (furniture against a wall): a concave corner
/// on the half of the supporting face that the ending face's front looks at.
void addCornerOnSupport(const std::vector<Wall>& faces, const FaceEnd& end, std::size_t support,
                        ReflectorList& found)
{
  Point2 alongSupport = faces[support].direction();
  if (dot(faces[end.face].frontNormal(), alongSupport) < 0) alongSupport = alongSupport * -1.0;
  if (classifyJoint(faces[end.face], end.away, faces[support], alongSupport) ==
      ReflectorKind::ConcaveCorner)
    found.add(ReflectorKind::ConcaveCorner, end.at, {end.face, support});
}
}  // namespace

std::vector<PointReflector> deriveCornersAndEdges(const std::vector<Wall>& faces)
{
  ReflectorList found(faces);
  for (std::size_t f = 0; f < faces.size(); ++f)
    for (int e = 0; e < 2; ++e)
    {
      const FaceEnd end = endOf(faces, f, e);
      std::vector<FaceEnd> sharedEnds;    // other faces ending at the same point
      std::vector<std::size_t> supports;  // faces this end lies on, between their ends
      for (std::size_t g = 0; g < faces.size(); ++g)
      {
        if (g == f) continue;
        for (int otherEnd = 0; otherEnd < 2; ++otherEnd)
          if (norm(endOf(faces, g, otherEnd).at - end.at) < kCoincidence)
            sharedEnds.push_back(endOf(faces, g, otherEnd));
        if (onFaceInterior(faces[g], end.at)) supports.push_back(g);
      }

      if (!supports.empty())  // any edge here is pressed flat against the support
        for (auto g : supports) addCornerOnSupport(faces, end, g, found);
      else if (sharedEnds.empty())
        found.add(ReflectorKind::ConvexEdge, end.at, {f});  // the free end of a wall
      else
        for (const auto& other : sharedEnds)
          if (other.face > f)  // each pair once
            if (auto kind = classifyJoint(faces[f], end.away, faces[other.face], other.away))
              found.add(*kind, end.at, {f, other.face});
    }
  return found.concaveThenConvex();
}

}  // namespace sonarslam::sim
