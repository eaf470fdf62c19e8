#include <sonarslam/core/angle.h>
#include <sonarslam/core/range_noise.h>
#include <sonarslam/sim/sonar_physics.h>

#include "plane_geometry.h"

#include <cmath>
#include <stdexcept>

namespace sonarslam::sim
{
using namespace geometry;

namespace
{
/// Speed of sound in dry air at `celsius` [m/s].
double speedOfSound(double celsius) { return 331.3 * std::sqrt(1.0 + celsius / 273.15); }

EchoSource sourceOf(ReflectorKind kind)
{
  switch (kind)
  {
    case ReflectorKind::ConcaveCorner: return EchoSource::ConcaveCorner;
    case ReflectorKind::ConvexEdge: return EchoSource::ConvexEdge;
    case ReflectorKind::Pole: return EchoSource::Pole;
  }
  return EchoSource::Pole;
}

/// Whether a point reflector can be seen from `at` at all, given the faces that form it.
bool facesAllowView(const World& world, const PointReflector& reflector, const Point2& at)
{
  if (reflector.kind == ReflectorKind::Pole) return true;
  bool inFrontOfAll = true, inFrontOfAny = false;
  for (auto f : reflector.faces)
  {
    const bool inFront = world.walls()[f].signedDistance(at) > 0;
    inFrontOfAll = inFrontOfAll && inFront;
    inFrontOfAny = inFrontOfAny || inFront;
  }
  // A retro-reflector works only from inside its wedge; an edge diffracts into all free space.
  return reflector.kind == ReflectorKind::ConcaveCorner ? inFrontOfAll : inFrontOfAny;
}
}  // namespace

SonarPhysics::SonarPhysics(PhysicsOptions options, double minRange, double maxRange,
                           double aperture)
    : options_(std::move(options)), minRange_(minRange), maxRange_(maxRange), aperture_(aperture)
{
  if (!(minRange_ >= 0 && maxRange_ > minRange_))
    throw std::invalid_argument("sonar physics needs 0 <= min range < max range");
  if (!(aperture_ > 0 && aperture_ < kPi))
    throw std::invalid_argument("sonar physics needs a beam aperture in (0, 180) degrees");
}

double SonarPhysics::onAxisMaxRange(EchoSource source, double poleRadius) const
{
  switch (source)
  {
    case EchoSource::Wall: return options_.wallMaxRange;
    case EchoSource::DiffuseWall: return options_.diffuseMaxRange;
    case EchoSource::ConcaveCorner: return options_.concaveCornerMaxRange;
    case EchoSource::ConvexEdge: return options_.convexEdgeMaxRange;
    case EchoSource::Pole:
      // Strength grows with sqrt(radius): (R / r)^k scaled by sqrt(a / a_ref).
      return options_.poleMaxRange *
             std::pow(poleRadius / options_.poleReferenceRadius,
                      0.5 / options_.spreadingExponent);
  }
  return 0;
}

double SonarPhysics::relativeStrength(EchoSource source, double range, double offAxis,
                                      double poleRadius) const
{
  const double sigma = degToRad(options_.beamSigmaDeg);
  const double spreading =
      std::pow(onAxisMaxRange(source, poleRadius) / range, options_.spreadingExponent);
  return spreading * std::exp(-(offAxis / sigma) * (offAxis / sigma));
}

double SonarPhysics::lobeHalfWidth(EchoSource source, double range, double poleRadius) const
{
  const double logMargin =
      options_.spreadingExponent * std::log(onAxisMaxRange(source, poleRadius) / range);
  if (logMargin < 0) return -1.0;
  return degToRad(options_.beamSigmaDeg) * std::sqrt(logMargin);
}

std::optional<Echo> SonarPhysics::wallEcho(const World& world, const Point2& at, double heading,
                                           std::size_t face) const
{
  const Wall& wall = world.walls()[face];
  const double distance = wall.signedDistance(at);
  if (distance <= 0 || !inRangeWindow(distance)) return std::nullopt;
  const Point2 normal = wall.frontNormal();
  const Point2 foot = at - normal * distance;
  const double along = dot(foot - wall.from, wall.direction());
  if (along < 0 || along > wall.length()) return std::nullopt;
  // Specular: the echo comes back only along the normal, so that is the off-axis angle.
  const double offAxis = angleDifference(std::atan2(-normal.y, -normal.x), heading);
  if (std::abs(offAxis) >= kPi / 2 || relativeStrength(EchoSource::Wall, distance, offAxis) < 1)
    return std::nullopt;
  if (world.pathBlocked(at, foot, {face}, World::npos)) return std::nullopt;
  return Echo{distance, EchoSource::Wall, face};
}

double SonarPhysics::diffuseStrength(double range, double offAxis, double incidence) const
{
  if (options_.diffuseMaxRange <= 0) return 0.0;
  const double cosine = std::max(0.0, std::cos(incidence));
  return relativeStrength(EchoSource::DiffuseWall, range, offAxis) *
         std::pow(cosine, options_.diffuseIncidenceExponent);
}

std::optional<Echo> SonarPhysics::diffuseEcho(const World& world, const Point2& at,
                                              double heading, std::size_t face) const
{
  const Wall& wall = world.walls()[face];
  if (wall.signedDistance(at) <= 0) return std::nullopt;
  // The part of the face inside the cone: P(u) = from + u (to - from) with both cone edges
  // on the proper side, each a linear condition in u.
  const double half = 0.5 * aperture_;
  const Point2 edgeRight = headingVector(heading - half), edgeLeft = headingVector(heading + half);
  const Point2 a = wall.from - at, ab = wall.to - wall.from;
  double lo = 0.0, hi = 1.0;
  // Keeps the u with c0 + c1 u >= 0 in [lo, hi].
  auto keep = [&lo, &hi](double c0, double c1) {
    if (std::abs(c1) < kParallel)
    {
      if (c0 < 0) hi = -1.0;
      return;
    }
    const double u = -c0 / c1;
    if (c1 > 0) lo = std::max(lo, u);
    else hi = std::min(hi, u);
  };
  keep(cross(edgeRight, a), cross(edgeRight, ab));  // left of the right edge
  keep(cross(a, edgeLeft), cross(ab, edgeLeft));    // right of the left edge
  if (lo > hi) return std::nullopt;
  // The nearest point of that part: distance is convex along the face, so clamp the foot.
  const double foot = -dot(a, ab) / dot(ab, ab);
  const Point2 p = wall.from + ab * std::clamp(foot, lo, hi);
  const double range = norm(p - at);
  if (range <= 0 || !inRangeWindow(range)) return std::nullopt;
  const double offAxis = angleDifference(bearing(at, p), heading);
  if (std::abs(offAxis) > half + 1e-9) return std::nullopt;  // the wedge behind the apex
  const double cosIncidence = std::clamp(dot((at - p) / range, wall.frontNormal()), 0.0, 1.0);
  if (diffuseStrength(range, offAxis, std::acos(cosIncidence)) < 1) return std::nullopt;
  if (world.pathBlocked(at, p, {face}, World::npos)) return std::nullopt;
  return Echo{range, EchoSource::DiffuseWall, face};
}

std::optional<Echo> SonarPhysics::pointEcho(const World& world, const Point2& at, double heading,
                                            std::size_t index) const
{
  const PointReflector& reflector = world.pointReflectors()[index];
  if (!facesAllowView(world, reflector, at)) return std::nullopt;
  const double centreDistance = norm(reflector.position - at);
  const double range = centreDistance - reflector.radius;
  if (range <= 0 || !inRangeWindow(range)) return std::nullopt;
  const double offAxis = angleDifference(bearing(at, reflector.position), heading);
  const EchoSource source = sourceOf(reflector.kind);
  if (std::abs(offAxis) >= kPi / 2 ||
      relativeStrength(source, range, offAxis, reflector.radius) < 1)
    return std::nullopt;
  const Point2 reflectionPoint =
      reflector.position + (at - reflector.position) * (reflector.radius / centreDistance);
  // Poles come last among the point reflectors, in the order of World::poles().
  const std::size_t firstPole = world.pointReflectors().size() - world.poles().size();
  const std::size_t poleIndex =
      reflector.kind == ReflectorKind::Pole ? index - firstPole : World::npos;
  if (world.pathBlocked(at, reflectionPoint, reflector.faces, poleIndex)) return std::nullopt;
  return Echo{range, source, index};
}

std::optional<Echo> SonarPhysics::firstEcho(const World& world, const Pose2& sensorInWorld) const
{
  const Point2 at{sensorInWorld.x, sensorInWorld.y};
  const double heading = sensorInWorld.phi;
  std::optional<Echo> first;
  auto keepEarliest = [&first](const std::optional<Echo>& candidate) {
    if (candidate && (!first || candidate->range < first->range)) first = candidate;
  };
  const bool diffuse = options_.diffuseMaxRange > 0;
  for (std::size_t f = 0; f < world.walls().size(); ++f)
  {
    const auto specular = wallEcho(world, at, heading, f);
    keepEarliest(specular || !diffuse ? specular : diffuseEcho(world, at, heading, f));
  }
  for (std::size_t r = 0; r < world.pointReflectors().size(); ++r)
    keepEarliest(pointEcho(world, at, heading, r));
  return first;
}

std::optional<double> SonarPhysics::ghostPathRange(const World& world,
                                                   const Pose2& sensorInWorld) const
{
  const Point2 at{sensorInWorld.x, sensorInWorld.y};
  const Point2 axis = headingVector(sensorInWorld.phi);
  const auto mirror = world.castRay(at, axis);
  if (!mirror) return std::nullopt;
  const Point2 normal = world.walls()[mirror->face].frontNormal();
  const Point2 bounced = axis - normal * (2.0 * dot(axis, normal));
  const Point2 bouncePoint = at + axis * mirror->distance;
  const auto far = world.castRay(bouncePoint, bounced);
  if (!far) return std::nullopt;
  const double range = mirror->distance + far->distance;
  if (!inRangeWindow(range)) return std::nullopt;
  return range;
}

double SonarPhysics::speedOfSoundFactor() const
{
  return speedOfSound(options_.calibrationTemperatureC) / speedOfSound(options_.airTemperatureC);
}

std::optional<double> SonarPhysics::echoRange(const World& world, const Pose2& sensorInWorld,
                                              Rng& rng) const
{
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::optional<double> range;
  if (const auto echo = firstEcho(world, sensorInWorld))
  {
    if (uniform(rng) >= options_.dropoutProbability) range = echo->range;
  }
  else if (uniform(rng) < options_.ghostProbability)
  {
    range = ghostPathRange(world, sensorInWorld);
  }

  if (range)
  {
    const double sigma = rangeSigma(options_.rangeNoiseFloor, options_.rangeNoiseFraction, *range);
    std::normal_distribution<double> noise(0.0, 1.0);
    *range = *range * speedOfSoundFactor() + sigma * noise(rng);
  }
  if (uniform(rng) < options_.crosstalkProbability)
  {
    // A stray echo from another transducer's pulse only shows when it arrives first.
    const double latest = range ? std::min(*range, maxRange_) : maxRange_;
    range = minRange_ + uniform(rng) * (latest - minRange_);
  }
  // At or past the end of the listening window nothing is heard (and a reading of exactly the
  // maximum would read back as "no echo" under the max-range convention).
  if (range && *range >= maxRange_) return std::nullopt;
  if (range && *range < minRange_) range = minRange_;
  // The driver's clip: what it reports above clip_range means "no echo" (RosAria: 5 m).
  if (range && options_.clipRange > 0 && *range > options_.clipRange) return std::nullopt;
  return range;
}

double SonarPhysics::reportedValue(const std::optional<double>& reading) const
{
  if (reading) return *reading;
  return options_.noEcho == NoEchoConvention::Zero ? 0.0 : maxRange_;
}

}  // namespace sonarslam::sim
