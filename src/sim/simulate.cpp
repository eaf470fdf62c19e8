#include <sonarslam/sim/rng.h>
#include <sonarslam/sim/scenario.h>
#include <sonarslam/sim/simulate.h>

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
}  // namespace

std::vector<Step> simulate(const Scenario& scenario, std::uint64_t seed)
{
  const WaypointPath path(scenario.path());
  Rng odometryRng = makeStream(seed, kOdometryStream);
  Rng sonarRng = makeStream(seed, kSonarStream);
  OdometryModel odometry(scenario.odometry(), path.poseAt(0));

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
    step.scan = fireRing(scenario, *step.truth, sonarRng);
    previous = now;
  }
  return steps;
}

}  // namespace sonarslam::sim
