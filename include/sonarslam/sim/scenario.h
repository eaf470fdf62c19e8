#pragma once
/// A simulation scenario: everything one scenario file says.
///
/// Scenario files are INI files (MRPT's reader, as every sonarslam configuration). Comments are
/// whole lines starting with `;` or `#`; a trailing `\` continues a value on the next line.
/// Distances are metres, angles whose key ends in `_deg` are degrees. Every key is checked: an
/// unknown key or section, a missing required key or a value out of range is a ScenarioError
/// naming the file, the section and the key.
///
///     ; Comments stand on lines of their own: "key = 1 ; note" would make the value "1 ; note".
///     [scenario]
///     ; name defaults to the file name without its extension
///     name = home_like
///     ; default seed (sonarslam simulate --seed overrides it)
///     seed = 1
///     ; time of step 0 in seconds since the Unix epoch; ring firings (steps) per second
///     start_time = 1700000000
///     rate_hz = 10
///     ; number of steps; 0 = until the end of the path
///     steps = 0
///
///     [ring]
///     ; uniform: `count` sensors on a circle of `radius`, the first at `first_heading_deg`,
///     ; ids 0.. counter-clockwise. Or layout = list with
///     ; sensors = id x y heading_deg, id x y heading_deg, ...
///     layout = uniform
///     count = 16
///     radius = 0.2
///     first_heading_deg = 0
///     ; beam cone (for the detectors' arcs), blanking range, end of the listening window
///     aperture_deg = 22.5
///     min_range = 0.15
///     max_range = 10.7
///
///     ; Optional: when each transducer fires (RingTimingOptions, core/ring_timing.h). The
///     ; default fires the whole ring at every step; sequential pings one sensor after another
///     ; from start_time on, and each step reports every sensor's latest ping.
///     [ring_timing]
///     firing = simultaneous
///     ; What each step publishes (RingPublish; only the simulator reads this key): latest =
///     ; the whole ring, each sensor's latest value (repeats included); fresh = only the
///     ; sensors that pinged since the previous step, each once.
///     publish = latest
///
///     ; Optional: PhysicsOptions (physics_options.h) and OdometryOptions (odometry_model.h).
///     [physics]
///     [odometry]
///     ; PathOptions (waypoint_path.h): start = x y heading_deg, waypoints = x y, x y, ...,
///     ; laps, speed, turn_rate_deg, final_heading_deg. No leg may run through an object.
///     [path]
///     start = 1 1 0
///     waypoints = 4 1, 4 3
///
///     ; A polyline of reflecting faces named "room". The front (reflecting) side is on the
///     ; left of the walking direction: list a room counter-clockwise.
///     [wall room]
///     points = 0 0, 6 0, 6 5, 0 5
///     closed = true
///     ; A solid box reflecting on its four outer faces: length along its yaw, then width.
///     [box sofa]
///     centre = 1.5 4.4
///     size = 2.0 0.9
///     yaw_deg = 0
///     ; A thin cylinder.
///     [pole leg_1]
///     centre = 2.5 2.0
///     radius = 0.025

#include <sonarslam/core/enum_names.h>
#include <sonarslam/core/ring_timing.h>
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
/// What the simulated driver publishes at each step (`[ring_timing] publish`).
enum class RingPublish
{
  /// The whole ring, each sensor's latest value: a value is repeated unchanged while the
  /// sensor has not pinged again (ARIA/RosAria's sonar message).
  Latest,
  /// Only the sensors that pinged since the previous step, each once (a driver that publishes
  /// each ping on its own, as a ROS sensor_msgs/Range per ping). The pings are the same as
  /// with `latest`, drawn in the same order: the two logs differ only in what they list. The
  /// first step lists the whole ring (its values as with `latest`), so that a reader knows
  /// the ring's geometry; a step in which no sensor pinged lists none (an observation
  /// without readings: the step, its time and odometry are kept).
  Fresh
};

/// `[ring_timing] publish`.
inline constexpr EnumNames<RingPublish, 2> kRingPublishNames{
    {{"latest", RingPublish::Latest}, {"fresh", RingPublish::Fresh}}};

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
  /// The optional [ring_timing] section (simultaneous firing when absent), checked against
  /// the ring.
  const RingTimingOptions& ringTiming() const { return ringTiming_; }
  /// `[ring_timing] publish` (latest when absent).
  RingPublish publish() const { return publish_; }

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
  RingTimingOptions ringTiming_;
  RingPublish publish_ = RingPublish::Latest;
  std::uint64_t seed_ = 1;
  double startTime_ = 0, rateHz_ = 10;
  std::size_t steps_ = 0;
};

}  // namespace sonarslam::sim
