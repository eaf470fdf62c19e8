#pragma once
/// Small hand-made runs for the io tests.

#include <sonarslam/core/sonar_scan.h>

#include <string>
#include <vector>

namespace sonarslam::test_support
{
/// `count` steps of a 4-sonar ring driving along x at 0.1 m per step, with truth slightly off
/// the odometry and one no-echo reading per step.
std::vector<Step> straightRun(std::size_t count);

/// A fresh path in the test's temporary folder.
std::string temporaryPath(const std::string& name);

}  // namespace sonarslam::test_support
