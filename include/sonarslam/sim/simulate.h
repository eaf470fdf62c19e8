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
/// error model) and the ring's readings at the true pose (nothing = no echo). The same seed
/// gives the same steps, bit for bit; odometry and sonar draw from separate random streams.
std::vector<Step> simulate(const Scenario& scenario, std::uint64_t seed);

}  // namespace sonarslam::sim
