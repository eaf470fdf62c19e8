#pragma once
/// Running a scenario: the robot drives its path, the ring fires at the scenario's rate.

#include <sonarslam/core/sonar_scan.h>

#include <cstdint>
#include <vector>

namespace sonarslam::sim
{
class Scenario;

/// Simulates every step of `scenario`: step i at time start_time + i / rate_hz holds the true
/// pose, the odometry pose (starting at the true start pose and drifting with the odometry
/// error model) and the ring's readings (nothing = no echo). With simultaneous firing (the
/// default [ring_timing]) the whole ring fires at the step's true pose. With sequential firing
/// each sensor pings at its schedule times (FiringSchedule with origin start_time), from the
/// true pose at that time, and each step reports every sensor's latest ping at or before the
/// step's time, repeated unchanged while no new ping came (as ARIA/RosAria do); before its
/// first ping a sensor reports no echo. With `[ring_timing] publish = fresh` each step after
/// the first lists only the sensors that pinged since the previous step (SonarScan::listed;
/// the ranges, and the random draws, are those of `publish = latest`). With simultaneous
/// firing every sensor pings at every step: both publish the whole ring. The same seed gives
/// the same steps, bit for bit;
/// odometry and sonar draw from separate random streams, the sonar's in firing order.
std::vector<Step> simulate(const Scenario& scenario, std::uint64_t seed);

}  // namespace sonarslam::sim
