// Corners and edges derived from the geometry: counts and kinds checked against hand-drawn cases.
#include <sonarslam/sim/world.h>

#include <gtest/gtest.h>

#include <algorithm>

namespace sonarslam::sim
{
namespace
{
std::size_t countKind(const World& world, ReflectorKind kind)
{
  const auto& all = world.pointReflectors();
  return std::count_if(all.begin(), all.end(),
                       [kind](const PointReflector& r) { return r.kind == kind; });
}

const PointReflector* reflectorAt(const World& world, Point2 at)
{
  for (const auto& r : world.pointReflectors())
    if (std::hypot(r.position.x - at.x, r.position.y - at.y) < 1e-9) return &r;
  return nullptr;
}
}  // namespace

TEST(SimWorld, CounterClockwiseRoomHasFourConcaveCornersFacingInwards)
{
  World world;
  world.addPolyline("room", {{0, 0}, {4, 0}, {4, 3}, {0, 3}}, true);
  ASSERT_EQ(world.walls().size(), 4u);
  EXPECT_EQ(countKind(world, ReflectorKind::ConcaveCorner), 4u);
  EXPECT_EQ(countKind(world, ReflectorKind::ConvexEdge), 0u);
  // Listed counter-clockwise, the first face (along +x) faces +y, into the room.
  EXPECT_NEAR(world.walls()[0].frontNormal().y, 1.0, 1e-12);
  EXPECT_GT(world.walls()[0].signedDistance({2, 1}), 0.0);
}

TEST(SimWorld, FreeStandingBoxHasFourConvexEdgesAndOutwardFaces)
{
  World world;
  world.addBox({"crate", {1, 1}, 1.0, 0.5, 0.0});
  ASSERT_EQ(world.walls().size(), 4u);
  EXPECT_EQ(countKind(world, ReflectorKind::ConvexEdge), 4u);
  EXPECT_EQ(countKind(world, ReflectorKind::ConcaveCorner), 0u);
  for (const auto& face : world.walls())
    EXPECT_LT(face.signedDistance({1, 1}), 0.0) << face.name << " must face away from the centre";
  EXPECT_NE(reflectorAt(world, {1.5, 1.25}), nullptr);
}

TEST(SimWorld, BoxAgainstWallTurnsItsBackCornersIntoConcaveCorners)
{
  // A 2 x 0.9 sofa against the top wall (y = 5) of a 6 x 5 room: its two back corners touch
  // the wall (no edge can diffract there; the sofa's sides and the wall form two concave
  // corners); its two front corners stay convex edges.
  World world;
  world.addPolyline("room", {{0, 0}, {6, 0}, {6, 5}, {0, 5}}, true);
  world.addBox({"sofa", {3.0, 4.55}, 2.0, 0.9, 0.0});
  EXPECT_EQ(countKind(world, ReflectorKind::ConcaveCorner), 4u + 2u);
  EXPECT_EQ(countKind(world, ReflectorKind::ConvexEdge), 2u);
  const auto* back = reflectorAt(world, {2.0, 5.0});
  ASSERT_NE(back, nullptr);
  EXPECT_EQ(back->kind, ReflectorKind::ConcaveCorner);
  const auto* front = reflectorAt(world, {4.0, 4.1});
  ASSERT_NE(front, nullptr);
  EXPECT_EQ(front->kind, ReflectorKind::ConvexEdge);
}

TEST(SimWorld, CorridorWithDoorsHasTheHandCountedCornersAndEdges)
{
  // Lower wall with one recessed door: its frame gives two convex edges (where the wall turns
  // away) and two concave corners (inside the recess). An upper wall ending freely at a doorway
  // gives one convex edge; both walls join the end walls in concave corners.
  World world;
  world.addPolyline("lower", {{0, 0}, {3, 0}, {3, -0.15}, {3.9, -0.15}, {3.9, 0}, {6, 0}}, false);
  world.addPolyline("east", {{6, 0}, {6, 2}}, false);
  world.addPolyline("upper", {{6, 2}, {2, 2}}, false);
  world.addPolyline("west", {{0, 2}, {0, 0}}, false);
  // Concave: 2 in the recess, (6,0), (6,2), (0,0). Convex: 2 door-frame edges, the free end of
  // "upper" at (2,2) and the free end of "west" at (0,2).
  EXPECT_EQ(countKind(world, ReflectorKind::ConcaveCorner), 5u);
  EXPECT_EQ(countKind(world, ReflectorKind::ConvexEdge), 4u);
  EXPECT_EQ(reflectorAt(world, {3, 0})->kind, ReflectorKind::ConvexEdge);
  EXPECT_EQ(reflectorAt(world, {3, -0.15})->kind, ReflectorKind::ConcaveCorner);
  EXPECT_EQ(reflectorAt(world, {2, 2})->kind, ReflectorKind::ConvexEdge);
}

TEST(SimWorld, PolesAreListedLastWithTheirRadius)
{
  World world;
  world.addBox({"crate", {1, 1}, 1.0, 0.5, 0.0});
  world.addPole({"leg", {3, 3}, 0.02});
  const auto& last = world.pointReflectors().back();
  EXPECT_EQ(last.kind, ReflectorKind::Pole);
  EXPECT_EQ(last.name, "leg");
  EXPECT_DOUBLE_EQ(last.radius, 0.02);
  EXPECT_STREQ(toString(last.kind), "pole");
}

TEST(SimWorld, PathsThroughFacesOrPolesAreBlocked)
{
  World world;
  world.addPolyline("screen", {{1, -1}, {1, 1}}, false);
  world.addPole({"post", {3, 0}, 0.1});
  EXPECT_TRUE(world.pathBlocked({0, 0}, {2, 0}, {}, World::npos));
  EXPECT_FALSE(world.pathBlocked({0, 0}, {2, 0}, {0}, World::npos));  // the face is the target
  EXPECT_TRUE(world.pathBlocked({2, 0}, {4, 0}, {}, World::npos));
  EXPECT_FALSE(world.pathBlocked({2, 0}, {4, 0}, {}, 0));
  EXPECT_FALSE(world.pathBlocked({0, 2}, {2, 2}, {}, World::npos));
}

TEST(SimWorld, BadObjectsAreRejected)
{
  World world;
  EXPECT_THROW(world.addPolyline("w", {{0, 0}}, false), std::invalid_argument);
  EXPECT_THROW(world.addPolyline("w", {{0, 0}, {0, 0}}, false), std::invalid_argument);
  EXPECT_THROW(world.addBox({"b", {0, 0}, 0.0, 1.0, 0.0}), std::invalid_argument);
  EXPECT_THROW(world.addPole({"p", {0, 0}, -0.1}), std::invalid_argument);
}

}  // namespace sonarslam::sim
