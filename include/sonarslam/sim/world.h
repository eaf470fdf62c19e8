#pragma once
/// The simulated world: reflecting faces (room walls and furniture), poles, and the point
/// reflectors (corners and edges) that follow from where faces meet.

#include <sonarslam/core/pose.h>

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace sonarslam::sim
{
/// One plane reflecting face seen from above: a segment that reflects on one side only, the
/// side on the left when walking from `from` to `to` (the free space it faces). Room walls are
/// listed counter-clockwise so that their front faces the inside; box faces face outwards.
struct Wall
{
  std::string name;
  Point2 from, to;

  double length() const;
  /// Unit vector along the face, from `from` to `to`.
  Point2 direction() const;
  /// Unit normal pointing into the free space the face reflects towards.
  Point2 frontNormal() const;
  /// Signed distance of `p` from the face's line: positive in front, negative behind.
  double signedDistance(const Point2& p) const;
};

/// A thin vertical cylinder (table leg, pole, pipe).
struct Pole
{
  std::string name;
  Point2 centre;
  double radius = 0;
};

/// A rectangular piece of furniture: solid, reflecting on its four outer faces.
struct Box
{
  std::string name;
  Point2 centre;
  double length = 0;  ///< Extent along the box's own x axis (at `yaw`).
  double width = 0;   ///< Extent along the box's own y axis.
  double yaw = 0;     ///< Radians.
};

/// The kinds of point reflector the sonar physics distinguishes (DESIGN.md section 3).
enum class ReflectorKind
{
  ConcaveCorner,  ///< Two faces meeting with their fronts towards each other: retro-reflector.
  ConvexEdge,     ///< Two faces meeting back to back, or the free end of a face: weak diffraction.
  Pole            ///< A thin cylinder: weak diffraction from its surface.
};

/// "concave_corner", "convex_edge" or "pole".
const char* toString(ReflectorKind kind);

/// A point-like echo source, as the TBF point detector should find it.
struct PointReflector
{
  ReflectorKind kind = ReflectorKind::ConcaveCorner;
  std::string name;      ///< "<face>/<face>" for corners and edges, the pole's name for poles.
  Point2 position;       ///< Corner vertex, edge point, or pole centre.
  double radius = 0;     ///< Pole radius (0 for corners and edges).
  /// Indices into World::walls() of the faces that meet here (none for poles). A concave
  /// corner is seen only from in front of all of them, an edge from in front of any.
  std::vector<std::size_t> faces;
};

/// Walls, boxes and poles, and the corners and edges they form. Build it with the add*
/// functions; the point reflectors are derived from the faces on every change:
///  - consecutive faces of one polyline or box meet in a corner (concave when their fronts look
///    at each other, convex when back to back; nearly straight joints form neither),
///  - a face ending on the inside of another face forms a concave corner with it (a cabinet
///    against a wall),
///  - the free ends of an open polyline are convex edges (door frames, wall ends).
class World
{
 public:
  /// Adds the faces from[0]->[1]->...; `closed` also joins the last point to the first.
  /// Throws std::invalid_argument for fewer than two points or a zero-length face.
  void addPolyline(const std::string& name, const std::vector<Point2>& points, bool closed);
  /// Adds the four outward faces of a box. Throws std::invalid_argument for a non-positive size.
  void addBox(const Box& box);
  /// Throws std::invalid_argument for a non-positive radius.
  void addPole(const Pole& pole);

  /// Every reflecting plane face (room walls and box faces), named "<object>#<face number>".
  const std::vector<Wall>& walls() const { return walls_; }
  const std::vector<Pole>& poles() const { return poles_; }
  const std::vector<Box>& boxes() const { return boxes_; }
  /// Concave corners, convex edges and poles, in that order.
  const std::vector<PointReflector>& pointReflectors() const { return reflectors_; }

  /// True when the straight path from `a` to `b` crosses a face or a pole. Faces in
  /// `ignoredFaces` and the pole `ignoredPole` (an index, or npos) are the target itself; a
  /// path merely touching a face within `touchTolerance` of `b` does not count.
  bool pathBlocked(const Point2& a, const Point2& b, const std::vector<std::size_t>& ignoredFaces,
                   std::size_t ignoredPole, double touchTolerance = 1e-6) const;

  /// Distance from `origin` along the unit direction `direction` to the first face hit, and
  /// which face; nothing when no face lies that way (poles are ignored: they scatter, they do
  /// not mirror).
  struct RayHit
  {
    double distance;
    std::size_t face;
  };
  std::optional<RayHit> castRay(const Point2& origin, const Point2& direction) const;

  static constexpr std::size_t npos = static_cast<std::size_t>(-1);

 private:
  void deriveReflectors();

  struct FaceChain  ///< Faces added together, in order (a polyline or a box).
  {
    std::size_t first, count;
    bool closed;
  };
  std::vector<Wall> walls_;
  std::vector<FaceChain> chains_;
  std::vector<Pole> poles_;
  std::vector<Box> boxes_;
  std::vector<PointReflector> reflectors_;
};

}  // namespace sonarslam::sim
