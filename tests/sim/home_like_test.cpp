// Scenario-level figures of home_like: the paper's adjacent-triplet premise and the final
// odometry error of its Table I.
#include <sonarslam/core/angle.h>
#include <sonarslam/sim/scenario.h>
#include <sonarslam/sim/simulate.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace sonarslam::sim
{
namespace
{
const std::string kHomeLike =
    std::string(SONARSLAM_SOURCE_DIR) + "/datasets/scenarios/home_like.ini";

struct HomeLikeRun
{
  Scenario scenario = Scenario::fromFile(kHomeLike);
  std::vector<Step> steps = simulate(scenario, scenario.defaultSeed());
};

const HomeLikeRun& homeLike()
{
  static const HomeLikeRun run;
  return run;
}

Point2 position(const Pose2& p) { return {p.x, p.y}; }

/// True when `face` is squarely in front of sensor `index` at `robot`: the sensor points along
/// the face's inward normal (within 1 deg), is in front of it, its perpendicular foot lies on
/// the face, and nothing stands on the perpendicular path. Pure geometry, no sonar involved.
bool facesSquarely(const World& world, std::size_t face, const SonarRing& ring, std::size_t index,
                   const Pose2& robot, double maxDistance)
{
  const Wall& wall = world.walls()[face];
  const Pose2 sensor = compose(robot, ring.sensor(index).onRobot);
  const Point2 at = position(sensor);
  const double distance = wall.signedDistance(at);
  if (distance <= 0 || distance > maxDistance) return false;
  const Point2 n = wall.frontNormal();
  if (std::abs(angleDifference(sensor.phi, std::atan2(-n.y, -n.x))) > degToRad(1.0)) return false;
  // Driving parallel to the face: the robot's heading lies along it.
  if (std::abs(std::sin(robot.phi - std::atan2(wall.direction().y, wall.direction().x))) >
      std::sin(degToRad(1.0)))
    return false;
  const Point2 foot = at - n * distance;
  const double along = (foot.x - wall.from.x) * wall.direction().x +
                       (foot.y - wall.from.y) * wall.direction().y;
  if (along < 0 || along > wall.length()) return false;
  return !world.pathBlocked(at, foot, {face}, World::npos);
}

/// True when the perpendicular of sensor `index` also reaches `face` (foot on it, unblocked).
bool reachesFace(const World& world, std::size_t face, const SonarRing& ring, std::size_t index,
                 const Pose2& robot)
{
  const Wall& wall = world.walls()[face];
  const Point2 at = position(compose(robot, ring.sensor(index).onRobot));
  const double distance = wall.signedDistance(at);
  if (distance <= 0) return false;
  const Point2 foot = at - wall.frontNormal() * distance;
  const double along = (foot.x - wall.from.x) * wall.direction().x +
                       (foot.y - wall.from.y) * wall.direction().y;
  return along >= 0 && along <= wall.length() &&
         !world.pathBlocked(at, foot, {face}, World::npos);
}
}  // namespace

TEST(SimHomeLike, IsFiftyMetresAroundTheTableReturningToTheStart)
{
  const auto& run = homeLike();
  const WaypointPath path(run.scenario.path());
  EXPECT_NEAR(path.length(), 50.0, 1e-9);  // 5 laps of a 3 m x 2 m rectangle
  const Pose2 first = *run.steps.front().truth, last = *run.steps.back().truth;
  EXPECT_NEAR(last.x - first.x, 0.0, 1e-9);
  EXPECT_NEAR(last.y - first.y, 0.0, 1e-9);
  EXPECT_NEAR(angleDifference(last.phi, first.phi), 0.0, 1e-9);
  // 50 m at 0.15 m/s (333.3 s) plus 20 quarter turns at 15 deg/s (120 s), at 10 Hz.
  EXPECT_EQ(run.steps.size(), static_cast<std::size_t>(std::ceil(4533.33 - 1e-6)) + 1);
  EXPECT_EQ(run.steps[10].time - run.steps[0].time, 1.0);
}

TEST(SimHomeLike, FinalOdometryErrorIsAboutThePapersTableOne)
{
  const auto& final = homeLike().steps.back();
  const double xErrorMm = 1000 * std::abs(final.odometry.x - final.truth->x);
  const double yErrorMm = 1000 * std::abs(final.odometry.y - final.truth->y);
  const double headingErrorDeg =
      radToDeg(std::abs(angleDifference(final.odometry.phi, final.truth->phi)));
  std::printf("home_like final odometry error: x %.1f mm, y %.1f mm, heading %.2f deg "
              "(paper: 218.7 mm, 283.4 mm, 9.6 deg)\n",
              xErrorMm, yErrorMm, headingErrorDeg);
  ::testing::Test::RecordProperty("odometry_error_x_mm", std::to_string(xErrorMm));
  ::testing::Test::RecordProperty("odometry_error_y_mm", std::to_string(yErrorMm));
  ::testing::Test::RecordProperty("odometry_error_heading_deg", std::to_string(headingErrorDeg));
  // Issue 2's bounds around the paper's 218.7 mm, 283.4 mm, 9.6 deg; heading must dominate.
  EXPECT_GE(xErrorMm, 100.0);
  EXPECT_LE(xErrorMm, 500.0);
  EXPECT_GE(yErrorMm, 100.0);
  EXPECT_LE(yErrorMm, 500.0);
  EXPECT_GE(headingErrorDeg, 5.0);
  EXPECT_LE(headingErrorDeg, 15.0);
}

TEST(SimHomeLike, OdometryErrorStaysInTheBoundsForOtherSeedsToo)
{
  // The systematic errors (wheelbase 0.5 % long, wheel radii 0.02 % apart) set the figures;
  // the slip noise only moves them a little, so the bounds hold whatever the seed.
  const auto& scenario = homeLike().scenario;
  for (std::uint64_t seed = 2; seed <= 6; ++seed)
  {
    const auto final = simulate(scenario, seed).back();
    const double headingErrorDeg =
        radToDeg(std::abs(angleDifference(final.odometry.phi, final.truth->phi)));
    EXPECT_GE(headingErrorDeg, 5.0) << seed;
    EXPECT_LE(headingErrorDeg, 15.0) << seed;
    for (double errorMm : {1000 * std::abs(final.odometry.x - final.truth->x),
                           1000 * std::abs(final.odometry.y - final.truth->y)})
    {
      EXPECT_GE(errorMm, 100.0) << seed;
      EXPECT_LE(errorMm, 500.0) << seed;
    }
  }
}

/// True when no point reflector (corner, edge, pole) lies within `cone` of the axis of sensor
/// `index` and nearer than `range`: nothing but the wall can answer first. Pure geometry.
bool beamClearOfPointReflectors(const World& world, const SonarRing& ring, std::size_t index,
                                const Pose2& robot, double range, double cone)
{
  const Pose2 sensor = compose(robot, ring.sensor(index).onRobot);
  for (const auto& reflector : world.pointReflectors())
  {
    const double dx = reflector.position.x - sensor.x, dy = reflector.position.y - sensor.y;
    if (std::hypot(dx, dy) - reflector.radius < range &&
        std::abs(angleDifference(std::atan2(dy, dx), sensor.phi)) < cone)
      return false;
  }
  return true;
}

TEST(SimHomeLike, ThreeAdjacentSonarsFacingAWallGiveSimilarRangesWithTheMiddleShortest)
{
  // The paper's line-feature premise (its section III-A): while the robot drives parallel to a
  // wall, the sonar facing the wall and its two ring neighbours all hear it, with similar
  // ranges, the middle one shortest. Geometry alone makes it so: each transducer measures its
  // own perpendicular distance, and the neighbours sit r (1 - cos 22.5 deg) = 15 mm further back
  // on the 0.2 m ring. Candidates are chosen by geometry from the true pose: driving parallel
  // to a face within 2 m, the middle sensor square to it, all three perpendiculars on the face
  // and unobstructed. The readings then decide.
  const auto& run = homeLike();
  const World& world = run.scenario.world();
  const SonarRing& ring = *run.scenario.ring();
  const double similarRange = 0.10;  // all three within 10 cm of each other
  struct Count
  {
    std::size_t candidates = 0, holds = 0;
    double fraction() const { return static_cast<double>(holds) / static_cast<double>(candidates); }
  } all, clear;
  for (std::size_t i = 1; i < run.steps.size(); ++i)
  {
    const Pose2 robot = *run.steps[i].truth;
    if (robot.phi != run.steps[i - 1].truth->phi) continue;  // turning: not driving parallel
    for (const auto& triplet : ring.adjacentTriplets())
      for (std::size_t face = 0; face < world.walls().size(); ++face)
      {
        if (!facesSquarely(world, face, ring, triplet.middle, robot, 2.0) ||
            !reachesFace(world, face, ring, triplet.clockwise, robot) ||
            !reachesFace(world, face, ring, triplet.counterClockwise, robot))
          continue;
        const auto& r = run.steps[i].scan.ranges;
        const auto cw = r[triplet.clockwise], mid = r[triplet.middle],
                   ccw = r[triplet.counterClockwise];
        bool holds = cw && mid && ccw;
        if (holds)
        {
          const double spread = std::max({*cw, *mid, *ccw}) - std::min({*cw, *mid, *ccw});
          holds = spread <= similarRange && *mid < *cw && *mid < *ccw;
        }
        // Clutter: a leg, a furniture edge or a corner inside one of the three beams (the
        // 30 deg strong-echo lobe) nearer than the wall can answer first.
        const double wallRange = world.walls()[face].signedDistance({robot.x, robot.y}) + 0.1;
        const bool uncluttered =
            beamClearOfPointReflectors(world, ring, triplet.clockwise, robot, wallRange, degToRad(30)) &&
            beamClearOfPointReflectors(world, ring, triplet.middle, robot, wallRange, degToRad(30)) &&
            beamClearOfPointReflectors(world, ring, triplet.counterClockwise, robot, wallRange, degToRad(30));
        ++all.candidates;
        all.holds += holds;
        if (uncluttered)
        {
          ++clear.candidates;
          clear.holds += holds;
        }
      }
  }
  std::printf("home_like triplet premise: %zu of %zu scans facing a parallel face (%.1f %%); "
              "with no corner, edge or leg in the three beams: %zu of %zu (%.1f %%)\n",
              all.holds, all.candidates, 100.0 * all.fraction(), clear.holds, clear.candidates,
              100.0 * clear.fraction());
  ::testing::Test::RecordProperty("triplet_premise_fraction", std::to_string(all.fraction()));
  ::testing::Test::RecordProperty("triplet_premise_fraction_uncluttered",
                                  std::to_string(clear.fraction()));
  // Enough candidates to mean something: every leg of the loop runs parallel to a face.
  ASSERT_GT(clear.candidates, 1000u);
  // Bound on clear walls: the 15 mm geometric margin against range noise of about 7 mm per
  // reading (0.5 % of 1.3 m plus 2 mm) puts each neighbour behind the middle with probability
  // ~0.94, both ~0.89; dropouts (1 % each) and crosstalk cost a few per cent more. A wall lobe
  // narrower than the 22.5 deg ring spacing would drive it to 0.
  EXPECT_GT(clear.fraction(), 0.80);
  EXPECT_LT(clear.fraction(), 1.0);  // noise must sometimes break it, as on real sonar
  // In the furnished room table legs, cabinet edges and corners inside a side beam answer
  // before the wall in a good part of the scans, as the paper's false point features on walls
  // attest; the premise must still hold in most of them.
  EXPECT_GT(all.fraction(), 0.5);
  EXPECT_LT(all.fraction(), clear.fraction());
}

}  // namespace sonarslam::sim
