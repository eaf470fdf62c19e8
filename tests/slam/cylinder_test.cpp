// Cylinder landmarks (issue 12 item 2): the shared model of a point feature of a cylinder
// against hand-computed geometry, its EKF Jacobians against central differences, and the
// radius fit from sightings.

#include <sonarslam/core/angle.h>
#include <sonarslam/core/measurement_models.h>
#include "slam/cylinder_fit.h"
#include "slam/ekf_slam_filter.h"
#include "slam/observation_models.h"

#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <random>

using namespace sonarslam;
using namespace sonarslam::slam;

TEST(SlamCylinder, SurfacePointFacesTheRobot)
{
  // Robot at (3, 4) heading 90 degrees, cylinder of radius 0.5 at the origin: the robot is
  // 5 m away along (0.6, 0.8), so the nearest surface point is 0.5 (0.6, 0.8) = (0.3, 0.4).
  // World offset from the robot (-2.7, -3.6); in the robot frame (x forward = world +y,
  // y left = world -x) that is (-3.6, 2.7): behind and to the left.
  const Vector3 robot(3.0, 4.0, kPi / 2);
  const Vector2 centre(0.0, 0.0);
  const Vector2 surface = models::cylinderSurfacePoint<double>(robot.head<2>(), centre, 0.5);
  EXPECT_NEAR(surface.x(), 0.3, 1e-12);
  EXPECT_NEAR(surface.y(), 0.4, 1e-12);
  const Vector2 z = models::observeCylinderPoint<double>(robot, centre, 0.5, Vector2::Zero());
  EXPECT_NEAR(z.x(), -3.6, 1e-12);
  EXPECT_NEAR(z.y(), 2.7, 1e-12);
  // The measured range is the distance to the centre less the radius: 4.5 m.
  EXPECT_NEAR(z.norm(), 4.5, 1e-12);
  // Radius 0: the plain point model.
  const Vector2 point = models::observePoint<double>(robot, centre);
  const Vector2 zero = models::observeCylinderPoint<double>(robot, centre, 0.0, Vector2(-0.15, 0.0));
  EXPECT_NEAR((point - zero).norm(), 0.0, 1e-12);
  // Seen from 1 m behind the robot (robot frame (-1, 0), heading +y: the world point (3, 3)):
  // the surface point faces (3, 3), 0.5 (1, 1) / sqrt(2) = (0.35355, 0.35355); world offset
  // from the robot (-2.64645, -3.64645), in the robot frame (-3.64645, 2.64645).
  const Vector2 lagged = models::observeCylinderPoint<double>(robot, centre, 0.5, Vector2(-1.0, 0.0));
  EXPECT_NEAR(lagged.x(), -4.0 + 0.5 / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(lagged.y(), 3.0 - 0.5 / std::sqrt(2.0), 1e-12);
}

TEST(SlamCylinder, JacobiansMatchNumeric)
{
  const double h = 1e-6;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-3.0, 3.0), angle(-kPi, kPi), radius(0.0, 0.4);
  for (int trial = 0; trial < 50; ++trial)
  {
    const Vector3 robot(u(rng), u(rng), angle(rng));
    Vector2 centre(u(rng), u(rng));
    if ((centre - robot.head<2>()).norm() < 1.0) centre += Vector2(2.0, 0.0);  // outside the cylinder
    const double r = radius(rng);
    const Vector2 view(-0.3 * trial / 50.0, 0.0);  // from the robot itself to 0.3 m behind it
    const auto predict = [&](const Vector3& x, const Vector2& c) { return predictCylinderPoint(x, c, r, view).h; };
    const PredictedMeasurement p = predictCylinderPoint(robot, centre, r, view);
    EXPECT_NEAR((p.h - models::observeCylinderPoint<double>(robot, centre, r, view)).norm(), 0.0, 1e-12);
    for (int k = 0; k < 3; ++k)
    {
      Vector3 plus = robot, minus = robot;
      plus[k] += h;
      minus[k] -= h;
      const Vector2 d = (predict(plus, centre) - predict(minus, centre)) / (2 * h);
      EXPECT_LT((p.dhByRobot.col(k) - d).cwiseAbs().maxCoeff(), 1e-6) << "trial " << trial << " robot " << k;
    }
    for (int k = 0; k < 2; ++k)
    {
      Vector2 plus = centre, minus = centre;
      plus[k] += h;
      minus[k] -= h;
      const Vector2 d = (predict(robot, plus) - predict(robot, minus)) / (2 * h);
      EXPECT_LT((p.dhByLandmark.col(k) - d).cwiseAbs().maxCoeff(), 1e-6) << "trial " << trial << " centre " << k;
    }
    // With a radius the centre's Jacobian is not the point model's: the surface point turns
    // with the centre (unless r = 0).
    if (r > 0.05)
    {
      EXPECT_GT((p.dhByLandmark - predictPoint(robot, centre).dhByLandmark).cwiseAbs().maxCoeff(), 1e-3);
    }
  }
}

namespace
{
/// Sightings of a cylinder from viewpoints on a circle of `distance` round it, at the angles
/// first + k step, without noise.
std::vector<CylinderView> viewsAround(const Eigen::Vector2d& centre, double radius, double distance,
                                      double first, double step, int count)
{
  std::vector<CylinderView> views;
  for (int k = 0; k < count; ++k)
  {
    const double a = first + k * step;
    const Eigen::Vector2d u(std::cos(a), std::sin(a));
    views.push_back({centre + radius * u, centre + distance * u});
  }
  return views;
}
}  // namespace

TEST(SlamCylinder, DirectionSpanIsTheSmallestHoldingArc)
{
  auto dir = [](double deg) { return Eigen::Vector2d(std::cos(degToRad(deg)), std::sin(degToRad(deg))); };
  EXPECT_NEAR(directionSpan({dir(10)}), 0.0, 1e-12);
  EXPECT_NEAR(directionSpan({dir(10), dir(50)}), degToRad(40), 1e-12);
  // Across the +-180 wrap: 170 and -170 are 20 degrees apart.
  EXPECT_NEAR(directionSpan({dir(170), dir(-170)}), degToRad(20), 1e-12);
  // Four quadrants: the largest gap is 90, so the arc is 270.
  EXPECT_NEAR(directionSpan({dir(0), dir(90), dir(180), dir(270)}), degToRad(270), 1e-12);
  // One direction thrice: no arc. Two 200 degrees apart counter-clockwise: the arc is the
  // other way round, 160.
  EXPECT_NEAR(directionSpan({dir(33), dir(33), dir(33)}), 0.0, 1e-12);
  EXPECT_NEAR(directionSpan({dir(0), dir(200)}), degToRad(160), 1e-12);
  // Against the definition, by brute force: the smallest, over each direction as the arc's
  // start, of the counter-clockwise turn to the farthest direction.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> angle(-180.0, 180.0), spread(1.0, 360.0);
  for (int trial = 0; trial < 300; ++trial)
  {
    const double centre = angle(rng), width = spread(rng);
    std::uniform_real_distribution<double> within(centre - width / 2, centre + width / 2);
    std::vector<Eigen::Vector2d> directions;
    for (int k = 2 + trial % 19; k > 0; --k) directions.push_back(dir(within(rng)));
    double smallest = 2 * kPi;
    for (const auto& start : directions)
    {
      double farthest = 0;
      for (const auto& d : directions)
      {
        double turn = std::atan2(start.x() * d.y() - start.y() * d.x(), start.dot(d));
        if (turn < 0) turn += 2 * kPi;
        farthest = std::max(farthest, turn);
      }
      smallest = std::min(smallest, farthest);
    }
    EXPECT_NEAR(directionSpan(directions), smallest, 1e-9) << trial;
  }
}

TEST(SlamCylinder, FitRecoversTheRadiusFromViewsAroundIt)
{
  // A 0.2 m column at (3, 2.5) seen from 1.4 m away over a half turn: exact views determine
  // r = 0.2 and the centre, starting from the first surface point (as a new landmark starts).
  const Eigen::Vector2d centre(3.0, 2.5);
  const auto views = viewsAround(centre, 0.2, 1.4, -1.0, 0.1, 32);
  const CylinderFit fit = fitCylinder(views, views.front().surface, 0.02, degToRad(30), 0.5);
  EXPECT_TRUE(fit.trusted);
  EXPECT_NEAR(fit.radius, 0.2, 1e-9);
  EXPECT_NEAR((fit.centre - centre).norm(), 0.0, 1e-9);
  EXPECT_NEAR(fit.span, 3.1, 1e-9);
  // sigma_r = sigma / sqrt(n (1 - |mean u|^2)): finite and below the per-point sigma here.
  EXPECT_GT(fit.radiusSigma, 0.0);
  EXPECT_LT(fit.radiusSigma, 0.02);
}

TEST(SlamCylinder, FitWithNoiseIsWithinItsSigma)
{
  // 40 noisy views (2 cm per axis) over 90 degrees: the radius within 3 sigma of 0.2.
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.02);
  const Eigen::Vector2d centre(-1.0, 0.5);
  auto views = viewsAround(centre, 0.2, 1.5, 0.3, degToRad(90.0 / 39), 40);
  for (auto& v : views) v.surface += Eigen::Vector2d(noise(rng), noise(rng));
  const CylinderFit fit = fitCylinder(views, views.front().surface, 0.02, degToRad(30), 0.5);
  ASSERT_TRUE(fit.trusted);
  EXPECT_NEAR(fit.radius, 0.2, 3 * fit.radiusSigma);
  EXPECT_LT(fit.radiusSigma, 0.03);
}

TEST(SlamCylinder, OneViewingDirectionIsNotTrusted)
{
  // Twenty sightings from one direction (the robot backing away along a ray): the surface
  // point never moves, r and the centre are confounded, so no radius is trusted; the fit
  // keeps r = 0 with the centre at the point seen.
  const Eigen::Vector2d centre(1.0, 1.0), u(0.6, 0.8);
  std::vector<CylinderView> views;
  for (int k = 0; k < 20; ++k) views.push_back({centre + 0.2 * u, centre + (1.0 + 0.1 * k) * u});
  const CylinderFit fit = fitCylinder(views, views.front().surface, 0.02, degToRad(30), 0.5);
  EXPECT_FALSE(fit.trusted);
  EXPECT_NEAR(fit.span, 0.0, 1e-9);
  EXPECT_FALSE(std::isfinite(fit.radiusSigma));
  EXPECT_NEAR(fit.radius, 0.0, 1e-12);
  EXPECT_NEAR((fit.centre - (centre + 0.2 * u)).norm(), 0.0, 1e-9);
}

TEST(SlamCylinder, NarrowSpanIsNotTrustedAndAPointStaysAtZero)
{
  // A 10-degree span: below the 30 asked for.
  const auto narrow = viewsAround(Eigen::Vector2d(0, 0), 0.2, 1.4, 0.0, degToRad(1.0), 11);
  EXPECT_FALSE(fitCylinder(narrow, narrow.front().surface, 0.02, degToRad(30), 0.5).trusted);
  // A corner (radius 0) seen over a half turn: the surface point never moves, r = 0.
  const auto corner = viewsAround(Eigen::Vector2d(2, -1), 0.0, 2.0, 0.0, 0.1, 30);
  const CylinderFit fit = fitCylinder(corner, corner.front().surface + Eigen::Vector2d(0.05, 0), 0.02,
                                      degToRad(30), 0.5);
  EXPECT_TRUE(fit.trusted);
  EXPECT_NEAR(fit.radius, 0.0, 1e-9);
  EXPECT_NEAR((fit.centre - Eigen::Vector2d(2, -1)).norm(), 0.0, 1e-9);
  // Seen from inside the cylinder's side the least-squares radius would be negative
  // (surface points moving against the view): clamped to 0.
  auto inverted = viewsAround(Eigen::Vector2d(0, 0), 0.2, 1.4, 0.0, 0.1, 20);
  for (auto& v : inverted) v.surface = -v.surface;
  EXPECT_NEAR(fitCylinder(inverted, Eigen::Vector2d(0, 0), 0.02, degToRad(30), 0.5).radius, 0.0, 1e-12);
}

namespace
{
/// What circleTheColumn's robot senses besides its exact odometry.
struct ColumnSensing
{
  OdometryNoiseModel odometryNoise;   ///< The filter's odometry model.
  std::optional<double> seenRadius;   ///< The point features' column radius (default: the true one).
  bool leftReading = false;           ///< Also the exact range of a sonar looking left, 5 mm sigma.
};

/// One lap on a circle of radius `distance` round a column of radius `radius` at `centre`,
/// counter-clockwise, heading along the circle, `steps` steps; at each step the column's
/// point feature: the surface point (of a column of `sensing.seenRadius`) facing the viewpoint
/// 0.15 m behind the robot (the model of the default cylinder_view_lag_m), with covariance
/// (2 cm)^2 I, and with `sensing.leftReading` a reading of the surface at distance - radius.
/// Returns the map.
std::vector<results::Landmark> circleTheColumn(const SlamOptions& options, const Eigen::Vector2d& centre,
                                               double radius, double distance, int steps,
                                               const ColumnSensing& sensing = {})
{
  EkfSlamFilter filter(options, sensing.odometryNoise);
  const double dphi = 2 * kPi / steps;
  // The chord between neighbouring positions on the circle, in the robot frame, and the turn.
  const Eigen::Vector3d increment(distance * std::sin(dphi), distance * (1 - std::cos(dphi)), dphi);
  Eigen::Vector3d robot(centre.x(), centre.y() - distance, 0.0);  // south of it, heading east
  filter.start(Pose2(robot.x(), robot.y(), robot.z()));
  for (int k = 0; k <= steps; ++k)
  {
    if (k > 0)
      robot = Eigen::Vector3d(
          robot.x() + std::cos(robot.z()) * increment.x() - std::sin(robot.z()) * increment.y(),
          robot.y() + std::sin(robot.z()) * increment.x() + std::cos(robot.z()) * increment.y(),
          wrapToPi(robot.z() + dphi));
    detect::StepFeatures f;
    f.step = std::size_t(k);
    f.time = 0.1 * k;
    const Eigen::Vector2d z = models::observeCylinderPoint<double>(
        robot, centre, sensing.seenRadius.value_or(radius), Eigen::Vector2d(-0.15, 0));
    detect::PointFeature p;
    p.position = {z.x(), z.y()};
    p.covariance = 0.02 * 0.02 * Eigen::Matrix2d::Identity();
    f.points.push_back(p);
    if (sensing.leftReading)
    {
      detect::RangeReading r;
      r.range = distance - radius;
      r.rangeStd = 0.005;
      r.transducer = Pose2(0, 0, kPi / 2);
      r.aperture = degToRad(30.0);
      r.minRange = 0.1;
      r.maxRange = 5.0;
      f.readings.push_back(r);
    }
    filter.processStep(f, k == 0 ? Eigen::Vector3d::Zero() : increment);
  }
  return filter.landmarks();
}
}  // namespace

TEST(SlamCylinder, AColumnSeenFromEverySideIsOneLandmarkWithItsRadius)
{
  // A 0.2 m column circled at 1.3 m with exact odometry and exact surface-point features: the
  // cylinder model keeps one landmark whose fitted radius and centre are the column's within
  // the 3 cm (measured: r 0.187 m, centre 2.4 cm off; the sightings before the radius
  // was known pull the robot's estimate, and the fit uses the sightings as placed then); the
  // paper's points (point_model = point) map the surface several times (its point moves
  // 2 r = 0.4 m round the lap, far beyond the 2 cm features' gate).
  SlamOptions options;
  options.useLines = false;
  const Eigen::Vector2d centre(3.0, 2.5);
  const auto map = circleTheColumn(options, centre, 0.2, 1.3, 160);
  ASSERT_EQ(map.size(), 1u);
  EXPECT_NEAR(map[0].radius, 0.2, 0.03);
  EXPECT_NEAR((map[0].params - centre).norm(), 0.0, 0.03);
  options.pointModel = PointModel::Point;
  const auto points = circleTheColumn(options, centre, 0.2, 1.3, 160);
  EXPECT_GT(points.size(), 1u);
  for (const auto& l : points) EXPECT_EQ(l.radius, 0.0);
}

namespace
{
/// Range readings of a cylinder of `radius` at `centre` from viewpoints `distance` from its
/// centre at directions first + k step: each the exact |c - t| - r, of sigma `sigma`.
std::vector<CylinderRange> rangesAround(const Eigen::Vector2d& centre, double radius, double distance,
                                        double first, double step, int count, double sigma)
{
  std::vector<CylinderRange> ranges;
  for (int k = 0; k < count; ++k)
  {
    const double a = first + k * step;
    ranges.push_back({centre + distance * Eigen::Vector2d(std::cos(a), std::sin(a)), distance - radius, 0.0,
                      sigma * sigma});
  }
  return ranges;
}
}  // namespace

TEST(SlamCylinder, RangeFitRecoversTheRadiusAndCentre)
{
  // A 0.2 m column at (3, 2.5), 40 exact ranges of 5 mm sigma from 1.4 m over 90 degrees,
  // starting from a centre 5 cm off (a new landmark starts at a surface point).
  const Eigen::Vector2d centre(3.0, 2.5);
  const auto ranges = rangesAround(centre, 0.2, 1.4, 0.3, degToRad(90.0 / 39), 40, 0.005);
  const CylinderFit fit = fitCylinderToRanges(ranges, centre + Eigen::Vector2d(0.05, 0.0), 0.1, degToRad(30), 0.5);
  EXPECT_TRUE(fit.trusted);
  // r's information once the centre's is taken out, with u_k the unit vectors from the
  // viewpoints to the centre: (n - (sum u)^T (sum u u^T)^-1 (sum u)) / sigma^2. The prior
  // r ~ N(0, 0.1^2) adds 1 / 0.1^2 and, the model being nearly linear, shrinks the exact
  // data's r by the ratio of the two (0.2 -> 0.1988 here: a 90-degree arc tells r from the
  // centre only to 7.7 mm); the centre moves with r along the mean direction (1.3 mm).
  Eigen::Matrix2d uu = Eigen::Matrix2d::Zero();
  Eigen::Vector2d su = Eigen::Vector2d::Zero();
  for (const auto& k : ranges)
  {
    const Eigen::Vector2d u = (centre - k.viewpoint).normalized();
    uu += u * u.transpose();
    su += u;
  }
  const double data = (double(ranges.size()) - su.dot(uu.inverse() * su)) / (0.005 * 0.005);
  const double prior = 1 / (0.1 * 0.1);
  EXPECT_NEAR(fit.radius, 0.2 * data / (data + prior), 2e-5);
  EXPECT_NEAR(fit.radiusSigma, 1 / std::sqrt(data + prior), 3e-5);  // its u_k at the fitted centre
  EXPECT_NEAR((fit.centre - centre).norm(), 0.0, 2e-3);
  // The span is taken at the fitted centre.
  EXPECT_NEAR(fit.span, degToRad(90.0), 2e-3);
  // Noisy readings: within 3 sigma of the radius.
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 0.005);
  auto noisy = ranges;
  for (auto& k : noisy) k.range += noise(rng);
  const CylinderFit noisyFit = fitCylinderToRanges(noisy, centre, 0.1, degToRad(30), 0.5);
  ASSERT_TRUE(noisyFit.trusted);
  EXPECT_NEAR(noisyFit.radius, 0.2, 3 * noisyFit.radiusSigma);
  // The fit tells the radius to 7.7 mm (above): trusted with a bound on its sigma above that,
  // not with one below it, though its span is the same.
  EXPECT_TRUE(fitCylinderToRanges(ranges, centre, 0.1, degToRad(30), 0.5, 0.008).trusted);
  EXPECT_FALSE(fitCylinderToRanges(ranges, centre, 0.1, degToRad(30), 0.5, 0.0075).trusted);
}

TEST(SlamCylinder, RangeFitOfACornerIsZeroAndANarrowSpanIsNotTrusted)
{
  // A corner (r = 0) over a half turn: r = 0 (clamped at 0 if the least squares went below).
  const auto corner = rangesAround(Eigen::Vector2d(2, -1), 0.0, 2.0, 0.0, 0.1, 30, 0.005);
  const CylinderFit fit = fitCylinderToRanges(corner, Eigen::Vector2d(2.03, -1.0), 0.1, degToRad(30), 0.5);
  EXPECT_TRUE(fit.trusted);
  EXPECT_NEAR(fit.radius, 0.0, 1e-6);
  EXPECT_NEAR((fit.centre - Eigen::Vector2d(2, -1)).norm(), 0.0, 1e-6);
  // Ten degrees of directions: below the 30 asked for.
  const auto narrow = rangesAround(Eigen::Vector2d(0, 0), 0.2, 1.4, 0.0, degToRad(1.0), 11, 0.005);
  EXPECT_FALSE(fitCylinderToRanges(narrow, Eigen::Vector2d(0, 0), 0.1, degToRad(30), 0.5).trusted);
}

TEST(SlamCylinder, WithReadingUpdatesAThinPolesRadiusIsTheReadingsAndAColumnsTheSightings)
{
  // point_updates = readings, circled at 1.3 m with exact odometry; a sonar looking left (at
  // the cylinder) reads the exact range each step, while the TBF sightings place the surface
  // 2 cm too far (the centimetres TBF errs by). The robot is known exactly (tiny prior, no
  // odometry noise): range-only readings of one landmark do not fix the heading, and a robot
  // allowed to turn about the cylinder would see it from a smaller circle than it drives.
  SlamOptions options;
  options.useLines = false;
  options.pointUpdates = PointUpdates::Readings;
  options.pointRangeStdM = 0;  // the readings weigh by their own sigma
  options.initialSigmaXyM = 1e-7;
  options.initialSigmaThetaDeg = 1e-7;
  options.initialSigmaTurnScale = 1e-7;
  options.initialSigmaRangeScale = 1e-9;
  ColumnSensing sensing;
  sensing.odometryNoise.sigmaXyPerM = sensing.odometryNoise.sigmaXyPerRad = sensing.odometryNoise.sigmaXyMin = 0;
  sensing.odometryNoise.sigmaThetaPerRad = sensing.odometryNoise.sigmaThetaPerM = 0;
  sensing.odometryNoise.sigmaThetaMin = 0;
  sensing.leftReading = true;
  const Eigen::Vector2d centre(3.0, 2.5);
  // A 3 cm pole seen as 1 cm: the sightings' fit (2 cm per axis over the last 5 m of the lap,
  // radius sigma about 4 mm) leaves 1 cm within 5 of its sigmas of 0, so the pole is thin and
  // its radius is the readings' fit, the true 3 cm.
  sensing.seenRadius = 0.01;
  const auto pole = circleTheColumn(options, centre, 0.03, 1.3, 160, sensing);
  ASSERT_EQ(pole.size(), 1u);
  EXPECT_NEAR(pole[0].radius, 0.03, 0.003);
  EXPECT_NEAR((pole[0].params - centre).norm(), 0.0, 0.005);
  // The readings' fit is used only once its radius sigma is at most
  // cylinder_readings_max_sigma_m: below what any fit here reaches (0.1 mm; a lap of 5 mm
  // readings tells the radius to about 1 mm), the sightings' 1 cm is the radius instead.
  SlamOptions strict = options;
  strict.cylinderReadingsMaxSigmaM = 1e-4;
  const auto untrusted = circleTheColumn(strict, centre, 0.03, 1.3, 160, sensing);
  ASSERT_EQ(untrusted.size(), 1u);
  EXPECT_NEAR(untrusted[0].radius, 0.01, 0.005);
  // A 0.2 m column seen as 0.18 m: many sigmas thick, so its radius is the sightings' 0.18 m
  // (on the column scenario the readings' fit, placed with estimated poses, is the one that
  // errs; here the poses are exact and the readings would be right). Its centre is off by
  // more than the radius's error (measured 3.3 cm; with the readings' 0.2 m radius it is
  // within 1 cm): readings from one side of a full lap only, each 2 cm short of the model.
  sensing.seenRadius = 0.18;
  const auto column = circleTheColumn(options, centre, 0.2, 1.3, 160, sensing);
  ASSERT_EQ(column.size(), 1u);
  EXPECT_NEAR(column[0].radius, 0.18, 0.005);
  EXPECT_LT((column[0].params - centre).norm(), 0.04);
}
