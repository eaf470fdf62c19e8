#pragma once
// A hand-made world for testing the filter without the detectors: a rectangular room with
// point reflectors, driven around on a rectangular loop, observed with known Gaussian noise.

#include <sonarslam/core/angle.h>
#include <sonarslam/detect/features.h>

#include <Eigen/Core>
#include <cmath>
#include <random>
#include <vector>

namespace sonarslam::slam::testing
{
struct Wall
{
  Eigen::Vector2d a, b;
};

struct SyntheticWorld
{
  std::vector<Eigen::Vector2d> points;
  std::vector<Wall> walls;
};

/// A 6 m x 4 m room (walls x = -1, x = 5, y = -1, y = 3) with four poles inside.
inline SyntheticWorld roomWorld()
{
  SyntheticWorld w;
  w.points = {{0.5, 2.2}, {3.5, 2.3}, {3.6, -0.3}, {0.4, -0.4}, {2.0, 1.0}};
  w.walls = {{{-1, -1}, {5, -1}}, {{5, -1}, {5, 3}}, {{5, 3}, {-1, 3}}, {{-1, 3}, {-1, -1}}};
  return w;
}

struct SyntheticStep
{
  Pose2 truth;
  Pose2 odometry;
  detect::StepFeatures features;
};

struct SyntheticNoise
{
  double pointSigma = 0.02;      // m, per axis
  double lineRhoSigma = 0.01;    // m
  double lineAlphaSigma = 0.01;  // rad
  double odometryXySigmaPerStep = 0.002;
  double odometryThetaSigmaPerStep = 0.002;
  double odometryThetaBiasPerStep = 0.0005;  // systematic heading drift, as real odometry has
  double sensorRange = 3.0;
  double readingSigma = 0.01;  // m, each range reading
};

/// The synthetic ring: 16 sonars 22.5 degrees apart on a circle of 0.2 m, beams of 25 degrees.
constexpr int kSyntheticSonars = 16;
constexpr double kSyntheticRingRadius = 0.2;
constexpr double kSyntheticAperture = 25.0 * kPi / 180.0;

/// Drives `loops` times around the 4 m x 2 m rectangle (0,0)-(4,2), 0.05 m or 0.1 rad per
/// step, and observes every point within range and every wall whose perpendicular foot lies
/// on it, with the noise given. Features are in the true robot frame (what a sensor sees).
/// Every step also brings one range reading per sonar of the synthetic ring (fired at the
/// step): the nearest of the points inside its cone and the walls whose normal through the
/// transducer lies inside it (with the foot on the wall), within range; none otherwise. Line
/// features name the sonar nearest their normal and its two neighbours.
inline std::vector<SyntheticStep> driveLoops(const SyntheticWorld& world, int loops,
                                            const SyntheticNoise& noise, unsigned seed)
{
  std::mt19937 rng(seed);
  std::normal_distribution<double> unit(0.0, 1.0);
  std::vector<Pose2> truths;
  Pose2 pose(0, 0, 0);
  truths.push_back(pose);
  const double legs[4] = {4.0, 2.0, 4.0, 2.0};
  for (int loop = 0; loop < loops; ++loop)
    for (double leg : legs)
    {
      for (int k = 0; k < int(std::lround(leg / 0.05)); ++k)
        truths.push_back(pose = compose(pose, Pose2(0.05, 0, 0)));
      for (int k = 0; k < 16; ++k)
        truths.push_back(pose = compose(pose, Pose2(0, 0, kPi / 2 / 16)));
    }

  std::vector<SyntheticStep> steps;
  Pose2 odometry = truths.front();
  for (std::size_t i = 0; i < truths.size(); ++i)
  {
    if (i > 0)
    {
      const Pose2 d = between(truths[i - 1], truths[i]);
      const Pose2 noisy(d.x + noise.odometryXySigmaPerStep * unit(rng),
                        d.y + noise.odometryXySigmaPerStep * unit(rng),
                        d.phi + noise.odometryThetaBiasPerStep + noise.odometryThetaSigmaPerStep * unit(rng));
      odometry = compose(odometry, noisy);
    }
    SyntheticStep s;
    s.truth = truths[i];
    s.odometry = odometry;
    s.features.step = i;
    s.features.time = 0.1 * double(i);
    s.features.odometry = odometry;
    const Eigen::Vector2d t(s.truth.x, s.truth.y);
    const double c = std::cos(s.truth.phi), sn = std::sin(s.truth.phi);
    for (const auto& p : world.points)
    {
      const Eigen::Vector2d d = p - t;
      if (d.norm() > noise.sensorRange) continue;
      detect::PointFeature f;
      f.position = Point2(c * d.x() + sn * d.y() + noise.pointSigma * unit(rng),
                          -sn * d.x() + c * d.y() + noise.pointSigma * unit(rng));
      f.covariance = Eigen::Matrix2d::Identity() * noise.pointSigma * noise.pointSigma;
      s.features.points.push_back(f);
    }
    for (const auto& w : world.walls)
    {
      const Eigen::Vector2d along = (w.b - w.a).normalized();
      const double u = (t - w.a).dot(along);
      if (u < 0 || u > (w.b - w.a).norm()) continue;
      const Eigen::Vector2d foot = w.a + u * along;
      if ((foot - t).norm() > noise.sensorRange) continue;
      // Robot-frame line: normal from the robot to the foot.
      const Eigen::Vector2d footRobot(c * (foot - t).x() + sn * (foot - t).y(),
                                      -sn * (foot - t).x() + c * (foot - t).y());
      detect::LineFeature f;
      f.rho = footRobot.norm() + noise.lineRhoSigma * unit(rng);
      f.alpha = wrapToPi(std::atan2(footRobot.y(), footRobot.x()) + noise.lineAlphaSigma * unit(rng));
      f.covariance << noise.lineRhoSigma * noise.lineRhoSigma, 0, 0,
          noise.lineAlphaSigma * noise.lineAlphaSigma;
      const Eigen::Vector2d n(std::cos(f.alpha), std::sin(f.alpha)), dir(-n.y(), n.x());
      // The seen segment: what a beam of +-22.5 degrees around the normal covers. Wide enough
      // that every wall's sightings from the loop overlap (the filter maps a wall seen in two
      // disjoint pieces as two lines, by design).
      const double halfLength = f.rho * std::tan(kPi / 8);
      const Eigen::Vector2d a = f.rho * n - halfLength * dir, b = f.rho * n + halfLength * dir;
      f.endpointA = Point2(a.x(), a.y());
      f.endpointB = Point2(b.x(), b.y());
      const int middle = int(std::lround(wrapToPi(f.alpha) / (2 * kPi / kSyntheticSonars)) + kSyntheticSonars) %
                         kSyntheticSonars;
      f.middleSensor = std::size_t(middle);
      f.clockwiseSensor = std::size_t((middle + kSyntheticSonars - 1) % kSyntheticSonars);
      f.counterClockwiseSensor = std::size_t((middle + 1) % kSyntheticSonars);
      s.features.lines.push_back(f);
    }
    for (int k = 0; k < kSyntheticSonars; ++k)
    {
      const double heading = 2 * kPi * k / kSyntheticSonars;
      const Pose2 mount(kSyntheticRingRadius * std::cos(heading), kSyntheticRingRadius * std::sin(heading),
                        heading);
      const Pose2 sensor = compose(s.truth, mount);
      const Eigen::Vector2d at(sensor.x, sensor.y);
      const auto inCone = [&](const Eigen::Vector2d& d) {
        return std::abs(angleDifference(std::atan2(d.y(), d.x()), sensor.phi)) <= kSyntheticAperture / 2;
      };
      double range = noise.sensorRange;
      for (const auto& p : world.points)
        if (inCone(p - at)) range = std::min(range, (p - at).norm());
      for (const auto& w : world.walls)
      {
        const Eigen::Vector2d along = (w.b - w.a).normalized();
        const double u = (at - w.a).dot(along);
        const Eigen::Vector2d foot = w.a + u * along;
        if (u >= 0 && u <= (w.b - w.a).norm() && inCone(foot - at)) range = std::min(range, (foot - at).norm());
      }
      if (range >= noise.sensorRange) continue;
      detect::RangeReading r;
      r.sensor = std::size_t(k);
      r.range = range + noise.readingSigma * unit(rng);
      r.rangeStd = noise.readingSigma;
      // The ring fired at the step: the mount is the transducer's pose in the step's frame.
      r.transducer = mount;
      r.aperture = kSyntheticAperture;
      r.minRange = 0.1;
      r.maxRange = noise.sensorRange;
      s.features.readings.push_back(r);
    }
    steps.push_back(s);
  }
  return steps;
}

}  // namespace sonarslam::slam::testing
