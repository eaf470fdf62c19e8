// The report's one number formatter (src/report/quantity.h): each kind of figure at the
// resolution it means (issue 9: millimetres to 0.1, degrees to 0.01, ratios to 2 digits,
// metres as millimetres where that reads better).
#include "quantity.h"

#include <gtest/gtest.h>

#include <limits>

using namespace sonarslam::report;

TEST(ReportQuantity, EachUnitHasItsResolution)
{
  EXPECT_EQ(formatQuantity(0.51003, Unit::Millimetres), "0.5");
  EXPECT_EQ(formatQuantity(2.7517e-05, Unit::Metres), "0.0 mm");  // 0.03 mm: below 0.1 mm
  EXPECT_EQ(formatQuantity(0.015286, Unit::Metres), "15.3 mm");
  EXPECT_EQ(formatQuantity(1.23456, Unit::Metres), "1.235 m");  // 1 m and more: metres, to 1 mm
  EXPECT_EQ(formatQuantity(0.011945, Unit::MillimetresPerMetre), "11.9 mm/m");
  EXPECT_EQ(formatQuantity(1.0142610507, Unit::Degrees), "1.01");
  EXPECT_EQ(formatQuantity(2.3521, Unit::Ratio), "2.35");
  EXPECT_EQ(formatQuantity(0.99706, Unit::Percent), "99.7 %");
  EXPECT_EQ(formatQuantity(565, Unit::Plain), "565");
  EXPECT_EQ(formatQuantity(132443.2, Unit::Plain), "132443");
  EXPECT_EQ(formatQuantity(2.67341, Unit::Plain), "2.673");
  EXPECT_EQ(formatQuantity(std::numeric_limits<double>::quiet_NaN(), Unit::Degrees), "-");
}

TEST(ReportQuantity, KeysNameTheirUnitBySuffixFromTheLastPartBack)
{
  EXPECT_EQ(unitOfKey("final_pose_error.ekf.x_mm"), Unit::Millimetres);
  EXPECT_EQ(unitOfKey("final_pose_error.ekf.theta_deg"), Unit::Degrees);
  EXPECT_EQ(unitOfKey("ate_rmse_m.ekf"), Unit::Metres);
  EXPECT_EQ(unitOfKey("rpe_per_m.smoother"), Unit::MillimetresPerMetre);
  EXPECT_EQ(unitOfKey("rpe_rot_deg_per_m.ekf"), Unit::Degrees);
  EXPECT_EQ(unitOfKey("innovation.within_2sigma"), Unit::Percent);
  EXPECT_EQ(unitOfKey("nees.fraction_inside_step_bounds"), Unit::Percent);
  EXPECT_EQ(unitOfKey("timing.ms_per_step"), Unit::Milliseconds);
  EXPECT_EQ(unitOfKey("smoother.covariance_seconds"), Unit::Seconds);
  EXPECT_EQ(unitOfKey("nees.mean"), Unit::Plain);
}
