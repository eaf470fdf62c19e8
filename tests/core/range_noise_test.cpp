// The sonar range noise model the simulator, the detectors, the filter and the calibration share.

#include <sonarslam/core/range_noise.h>

#include <gtest/gtest.h>

#include <cmath>

namespace sonarslam
{
TEST(CoreRangeNoise, TheFloorAndTheProportionalPartAddInVariance)
{
  // The defaults: 2 mm and 0.5 % of the range.
  // At zero range only the floor is left.
  EXPECT_DOUBLE_EQ(rangeSigma(0.002, 0.005, 0.0), 0.002);
  // At 0.4 m both parts are 2 mm: sqrt(2) x 2 mm = 2.828 mm, not their sum (4 mm).
  EXPECT_NEAR(rangeSigma(0.002, 0.005, 0.4), 0.002 * std::sqrt(2.0), 1e-15);
  // At 1 m: sqrt(4 + 25) mm = 5.385 mm (the sum: 7 mm).
  EXPECT_NEAR(rangeSigma(0.002, 0.005, 1.0), std::sqrt(29.0) * 1e-3, 1e-15);
  // Far off the proportional part is nearly all: 10 m, sqrt(0.002^2 + 0.05^2) = 0.050040 m.
  EXPECT_NEAR(rangeSigma(0.002, 0.005, 10.0), 0.0500400, 1e-7);
  // Without a proportional part the floor is the sigma at every range.
  EXPECT_DOUBLE_EQ(rangeSigma(0.003, 0.0, 7.0), 0.003);
}

}  // namespace sonarslam
