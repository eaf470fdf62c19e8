#pragma once
/// The echo one sonar transducer hears in a World (DESIGN.md section 3).

#include <sonarslam/core/angle.h>
#include <sonarslam/core/pose.h>
#include <sonarslam/sim/physics_options.h>
#include <sonarslam/sim/rng.h>
#include <sonarslam/sim/world.h>

#include <cstddef>
#include <optional>

namespace sonarslam::sim
{
/// What produced an echo.
enum class EchoSource
{
  Wall,           ///< Specular reflection from a plane face (index into World::walls()).
  ConcaveCorner,  ///< Index into World::pointReflectors(), as are the next two.
  ConvexEdge,
  Pole,
  /// Diffuse backscatter from a rough plane face (index into World::walls()), heard when its
  /// specular echo is not (PhysicsOptions::diffuseMaxRange).
  DiffuseWall
};

/// One noise-free echo: its range and which reflector returned it.
struct Echo
{
  double range = 0;
  EchoSource source = EchoSource::Wall;
  std::size_t index = 0;
};

/// Sonar echo physics with occlusion.
///
///  - Plane faces reflect specularly: a face echoes only when the sensor is in front of it, the
///    foot of the perpendicular from the transducer lies on the face, and the face's normal is
///    inside the wall lobe; the range is the perpendicular distance.
///  - Concave corners retro-reflect from wherever they are in front of both faces; convex edges
///    (in front of either face) and poles diffract; all at the distance to the reflection point,
///    with the off-axis angle of the bearing to it.
///  - Each class's lobe and reach follow from PhysicsOptions' amplitude model.
///  - With diffuse backscatter on, a face in front of the transducer whose specular echo is not
///    heard answers weakly from its nearest point inside the beam cone (half the aperture
///    around the axis), at the distance to that point, when the diffuse amplitude model
///    (physics_options.h) says so: oblique walls are heard, but only from short range.
///  - The path from transducer to reflection point must not cross another face or pole.
///  - The first echo wins: the shortest detected range at or beyond the blanking range
///    (the ring's minimum range) and within the ring's maximum range.
class SonarPhysics
{
 public:
  /// `minRange` is the blanking range (echoes that arrive earlier are masked), `maxRange` the
  /// end of the listening window, `aperture` the full beam cone angle [rad] (the ring's), where
  /// diffuse echoes come from. Throws std::invalid_argument for an empty interval or an
  /// aperture outside (0, pi).
  SonarPhysics(PhysicsOptions options, double minRange, double maxRange,
               double aperture = kDefaultAperture);

  /// 22.5 degrees, the default [ring] aperture_deg.
  static constexpr double kDefaultAperture = degToRad(22.5);

  /// The noise-free first echo for a transducer at `sensorInWorld` (heading = beam axis).
  std::optional<Echo> firstEcho(const World& world, const Pose2& sensorInWorld) const;

  /// A reading with every error source: a double-bounce ghost on a specular miss, dropouts,
  /// the speed-of-sound error, range noise and crosstalk, then the driver's clip
  /// (clip_range). Nothing = no echo.
  std::optional<double> echoRange(const World& world, const Pose2& sensorInWorld,
                                  Rng& rng) const;

  /// The range of the double-bounce path a specular miss along the axis can produce: the beam
  /// mirrors off the first face it meets (which stays silent) and returns from the next face.
  /// Nothing when there is no such path within the maximum range.
  std::optional<double> ghostPathRange(const World& world, const Pose2& sensorInWorld) const;

  /// Echo strength relative to the detection threshold (detected when >= 1).
  double relativeStrength(EchoSource source, double range, double offAxis,
                          double poleRadius = 0) const;
  /// The largest off-axis angle at which a reflector of this class is detected at `range`
  /// (negative when it is not detected even on the axis).
  double lobeHalfWidth(EchoSource source, double range, double poleRadius = 0) const;
  /// Diffuse echo strength relative to the threshold at `range`, `offAxis` off the axis and
  /// `incidence` from the face's normal (0 when diffuse backscatter is off).
  double diffuseStrength(double range, double offAxis, double incidence) const;

  /// The value the hardware reports for a reading: the range, or for no echo 0 or the
  /// maximum range according to the no-echo convention.
  double reportedValue(const std::optional<double>& reading) const;

  /// Reported range / true range: the speed of sound assumed over the one in the air.
  double speedOfSoundFactor() const;

  const PhysicsOptions& options() const { return options_; }
  double minRange() const { return minRange_; }
  double maxRange() const { return maxRange_; }
  double aperture() const { return aperture_; }

 private:
  double onAxisMaxRange(EchoSource source, double poleRadius) const;
  std::optional<Echo> wallEcho(const World& world, const Point2& at, double heading,
                               std::size_t face) const;
  std::optional<Echo> pointEcho(const World& world, const Point2& at, double heading,
                                std::size_t reflector) const;
  std::optional<Echo> diffuseEcho(const World& world, const Point2& at, double heading,
                                  std::size_t face) const;
  bool inRangeWindow(double range) const { return range >= minRange_ && range <= maxRange_; }

  PhysicsOptions options_;
  double minRange_, maxRange_, aperture_;
};

}  // namespace sonarslam::sim
