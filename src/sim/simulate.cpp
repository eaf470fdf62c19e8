#include <sonarslam/core/ring_timing.h>
#include <sonarslam/sim/rng.h>
#include <sonarslam/sim/scenario.h>
#include <sonarslam/sim/simulate.h>

#include <algorithm>
#include <limits>

namespace sonarslam::sim
{
namespace
{
constexpr std::uint64_t kOdometryStream = 1;
constexpr std::uint64_t kSonarStream = 2;

SonarScan fireRing(const Scenario& scenario, const Pose2& truePose, Rng& rng)
{
  SonarScan scan;
  scan.ring = scenario.ring();
  scan.ranges.reserve(scan.ring->size());
  for (const auto& sensor : scan.ring->sensors())
    scan.ranges.push_back(
        scenario.physics().echoRange(scenario.world(), compose(truePose, sensor.onRobot), rng));
  return scan;
}

/// The ring as a sequentially firing driver reports it: every sensor pings by the schedule
/// from its own true pose at its firing time, and each publish repeats each sensor's latest
/// value (the identical double when it has not pinged since the previous publish) or, with
/// `[ring_timing] publish = fresh`, lists only the sensors that pinged (SonarScan::listed).
class SequentialRing
{
 public:
  SequentialRing(const Scenario& scenario, const WaypointPath& path)
      : scenario_(scenario),
        path_(path),
        // Times relative to start_time: absolute epoch seconds would leave only ~0.2 us of
        // resolution to decide which ping came first.
        schedule_(scenario.ringTiming(), *scenario.ring(), 0.0),
        latest_(scenario.ring()->size()),
        lastPing_(scenario.ring()->size(), -std::numeric_limits<double>::infinity())
  {
  }

  /// The scan published at `t` seconds after the start.
  SonarScan publish(double t, Rng& rng)
  {
    const auto& sensors = scenario_.ring()->sensors();
    // The pings since the previous publish. Only each sensor's latest counts (an earlier one
    // would be overwritten unseen when the ring cycles faster than the publish rate). Pings
    // before the start are not simulated: until its first ping a sensor reports no echo.
    std::vector<std::pair<double, std::size_t>> pings;
    for (std::size_t s = 0; s < sensors.size(); ++s)
    {
      const double fired = schedule_.latestFiring(s, t);
      if (fired >= 0.0 && fired > lastPing_[s] + 0.5 * schedule_.cycle())
        pings.emplace_back(fired, s);
    }
    // In firing order, so that the sonar stream is drawn in time order.
    std::sort(pings.begin(), pings.end());
    std::vector<bool> pinged(sensors.size(), false);
    for (const auto& [fired, s] : pings)
    {
      latest_[s] = scenario_.physics().echoRange(
          scenario_.world(), compose(path_.poseAt(fired), sensors[s].onRobot), rng);
      lastPing_[s] = fired;
      pinged[s] = true;
    }
    SonarScan scan{scenario_.ring(), latest_};
    // publish = fresh lists the sensors that pinged, after the first publish (which lists
    // the whole ring, so that a reader knows it). The values are the same either way.
    if (scenario_.publish() == RingPublish::Fresh && published_) scan.listed = std::move(pinged);
    published_ = true;
    return scan;
  }

 private:
  const Scenario& scenario_;
  const WaypointPath& path_;
  FiringSchedule schedule_;
  std::vector<std::optional<double>> latest_;
  std::vector<double> lastPing_;
  bool published_ = false;
};
}  // namespace

std::vector<Step> simulate(const Scenario& scenario, std::uint64_t seed)
{
  const WaypointPath path(scenario.path());
  Rng odometryRng = makeStream(seed, kOdometryStream);
  Rng sonarRng = makeStream(seed, kSonarStream);
  OdometryModel odometry(scenario.odometry(), path.poseAt(0));
  const bool sequential = scenario.ringTiming().firing == RingFiring::Sequential;
  SequentialRing ring(scenario, path);

  std::vector<Step> steps(scenario.stepCount());
  Progress previous;
  for (std::size_t i = 0; i < steps.size(); ++i)
  {
    const double t = static_cast<double>(i) / scenario.rateHz();
    const Progress now = path.progressAt(t);
    Step& step = steps[i];
    step.index = i;
    step.time = scenario.startTime() + t;
    step.truth = path.poseAt(t);
    step.odometry = i == 0 ? odometry.pose()
                           : odometry.advance(now.distance - previous.distance,
                                              now.rotation - previous.rotation, odometryRng);
    step.scan = sequential ? ring.publish(t, sonarRng) : fireRing(scenario, *step.truth, sonarRng);
    previous = now;
  }
  return steps;
}

}  // namespace sonarslam::sim
