#pragma once
/// A simulation scenario: everything one scenario file says.
///
/// Scenario files are INI files (MRPT's reader, as every sonarslam configuration). Comments are
/// whole lines starting with `;` or `#`; a trailing `\` continues a value on the next line.
/// Distances are metres, angles whose key ends in `_deg` are degrees. Every key is checked: an
/// unknown key or section, a missing required key or a value out of range is a ScenarioError
/// naming the file, the section and the key.
///
///     [scenario]
///     name = home_like            ; optional, defaults to the file name without extension
///     seed = 1                    ; default seed (sonarslam simulate --seed overrides it)
///     start_time = 1700000000     ; time of step 0, seconds since the Unix epoch
///     rate_hz = 10                ; ring firings (steps) per second
///     steps = 0                   ; number of steps; 0 = until the path's end is reached
///
///     [ring]                      ; the sonar ring
///     layout = uniform            ; uniform: `count` sensors on a circle of `radius`, the
///     count = 16                  ;   first at `first_heading_deg`, ids 0.. counter-clockwise
///     radius = 0.2
///     first_heading_deg = 0
///     ; layout = list  with  sensors = id x y heading_deg, id x y heading_deg, ...
///     aperture_deg = 22.5         ; beam cone, for the arcs of the detectors
///     min_range = 0.15            ; blanking: echoes arriving earlier are masked
///     max_range = 10.7            ; end of the listening window
///
///     [physics]                   ; optional: PhysicsOptions (physics_options.h)
///     [odometry]                  ; optional: OdometryOptions (odometry_model.h)
///     [path]                      ; PathOptions (waypoint_path.h): start, waypoints, laps, ...
///
///     [wall room]                 ; a polyline of reflecting faces named "room"; the front
///     points = 0 0, 6 0, 6 5, 0 5 ;   (reflecting) side is on the left of the walking
///     closed = true               ;   direction: list rooms counter-clockwise
///     [box sofa]                  ; a solid box, reflecting on its four outer faces
///     centre = 1.5 4.4
///     size = 2.0 0.9              ; length (along its yaw) and width
///     yaw_deg = 0
///     [pole leg_1]                ; a thin cylinder
///     centre = 2.5 2.0
///     radius = 0.025

#include <sonarslam/core/sonar_ring.h>
#include <sonarslam/sim/odometry_model.h>
#include <sonarslam/sim/sonar_physics.h>
#include <sonarslam/sim/waypoint_path.h>
#include <sonarslam/sim/world.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

namespace sonarslam::sim
{
/// A scenario file that cannot be used: the message names the file, section, key and problem.
struct ScenarioError : std::runtime_error
{
  using std::runtime_error::runtime_error;
};

/// The world, sonar ring, physics, path, odometry error model, rate and seed of one run.
class Scenario
{
 public:
  /// Reads and checks a scenario file; throws ScenarioError (also for a missing file).
  static Scenario fromFile(const std::string& path);
  /// Parses scenario text; `sourceName` names it in error messages (a file name or "<rawlog>").
  static Scenario fromText(const std::string& text, const std::string& sourceName);

  /// The text it was read from, to embed in a rawlog so that evaluators can rebuild the world.
  const std::string& text() const { return text_; }
  const std::string& name() const { return name_; }
  const std::string& sourceName() const { return sourceName_; }

  const World& world() const { return world_; }
  std::shared_ptr<const SonarRing> ring() const { return ring_; }
  const SonarPhysics& physics() const { return *physics_; }
  const PathOptions& path() const { return path_; }
  const OdometryOptions& odometry() const { return odometry_; }

  std::uint64_t defaultSeed() const { return seed_; }
  double startTime() const { return startTime_; }  ///< Seconds since the Unix epoch.
  double rateHz() const { return rateHz_; }
  /// Steps to simulate: the file's `steps`, or as many as the path takes (0 in the file).
  std::size_t stepCount() const;

 private:
  Scenario() = default;

  std::string text_, name_, sourceName_;
  World world_;
  std::shared_ptr<const SonarRing> ring_;
  std::shared_ptr<const SonarPhysics> physics_;
  PathOptions path_;
  OdometryOptions odometry_;
  std::uint64_t seed_ = 1;
  double startTime_ = 0, rateHz_ = 10;
  std::size_t steps_ = 0;
};

}  // namespace sonarslam::sim
