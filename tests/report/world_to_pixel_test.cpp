#include "report/world_to_pixel.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace sonarslam::report;

// World [0,10] x [0,5] into a 400 x 400 area at (100, 50): the x span limits the scale to
// 400/10 = 40 px/m (y would allow 80), so the drawing is 400 x 200 px, centred vertically with
// (400 - 200)/2 = 100 px spare above and below. y points up, pixels v down.
TEST(ReportWorldToPixel, EqualAspectFitsAndCentresHandComputedCase)
{
  const Bounds world{0, 10, 0, 5, true};
  const auto t = WorldToPixel::equalAspect(world, PixelRect{100, 50, 400, 400});
  EXPECT_DOUBLE_EQ(t.pixelsPerUnitX(), 40);
  EXPECT_DOUBLE_EQ(t.pixelsPerUnitY(), 40);
  const Pixel origin = t.toPixel(0, 0);  // bottom-left: u = 100, v = 50 + 400 - 100
  EXPECT_DOUBLE_EQ(origin.u, 100);
  EXPECT_DOUBLE_EQ(origin.v, 350);
  const Pixel far = t.toPixel(10, 5);  // top-right: u = 100 + 400, v = 50 + 100
  EXPECT_DOUBLE_EQ(far.u, 500);
  EXPECT_DOUBLE_EQ(far.v, 150);
  const Pixel centre = t.toPixel(5, 2.5);  // the area's centre (300, 250)
  EXPECT_DOUBLE_EQ(centre.u, 300);
  EXPECT_DOUBLE_EQ(centre.v, 250);
  // The whole area is visible: y from 2.5 - 200/40 to 2.5 + 200/40.
  EXPECT_DOUBLE_EQ(t.visible().yMin, -2.5);
  EXPECT_DOUBLE_EQ(t.visible().yMax, 7.5);
  EXPECT_DOUBLE_EQ(t.visible().xMin, 0);
  EXPECT_DOUBLE_EQ(t.visible().xMax, 10);
}

// A tall world [0,1] x [0,4] into 200 x 200: y limits the scale to 50 px/m, the 50 px wide
// drawing is centred horizontally (75 px spare on each side).
TEST(ReportWorldToPixel, EqualAspectCentresHorizontallyWhenTheWorldIsTall)
{
  const auto t = WorldToPixel::equalAspect(Bounds{0, 1, 0, 4, true}, PixelRect{0, 0, 200, 200});
  EXPECT_DOUBLE_EQ(t.pixelsPerUnitX(), 50);
  EXPECT_DOUBLE_EQ(t.toPixel(0, 0).u, 75);
  EXPECT_DOUBLE_EQ(t.toPixel(1, 4).u, 125);
  EXPECT_DOUBLE_EQ(t.toPixel(1, 4).v, 0);
}

// Time series: [0,100] s x [-1,1] over 200 x 100 px: 2 px/s and 50 px/unit, independently.
TEST(ReportWorldToPixel, StretchedUsesIndependentScales)
{
  const auto t = WorldToPixel::stretched(Bounds{0, 100, -1, 1, true}, PixelRect{0, 0, 200, 100});
  EXPECT_DOUBLE_EQ(t.pixelsPerUnitX(), 2);
  EXPECT_DOUBLE_EQ(t.pixelsPerUnitY(), 50);
  EXPECT_DOUBLE_EQ(t.toPixel(0, -1).u, 0);
  EXPECT_DOUBLE_EQ(t.toPixel(0, -1).v, 100);
  EXPECT_DOUBLE_EQ(t.toPixel(50, 0).u, 100);
  EXPECT_DOUBLE_EQ(t.toPixel(50, 0).v, 50);
}

TEST(ReportWorldToPixel, ToWorldInvertsToPixel)
{
  const auto t = WorldToPixel::equalAspect(Bounds{-3, 7, 2, 4, true}, PixelRect{10, 20, 300, 90});
  double x = 0, y = 0;
  t.toWorld(t.toPixel(1.25, 3.5), x, y);
  EXPECT_NEAR(x, 1.25, 1e-12);
  EXPECT_NEAR(y, 3.5, 1e-12);
}

// A single point has no extent: it is widened to the minimum span (1 m, centred), then padded
// by 10 % of that span on each side: x in [2 - 0.5 - 0.1, 2 + 0.5 + 0.1].
TEST(ReportWorldToPixel, PaddingWidensADegenerateBox)
{
  Bounds b;
  EXPECT_FALSE(b.valid);
  b.include(2, 3);
  b.include(std::nan(""), 0);  // ignored
  const Bounds p = b.padded(0.1, 1.0);
  EXPECT_DOUBLE_EQ(p.xMin, 1.4);
  EXPECT_DOUBLE_EQ(p.xMax, 2.6);
  EXPECT_DOUBLE_EQ(p.yMin, 2.4);
  EXPECT_DOUBLE_EQ(p.yMax, 3.6);
}

// Axes of different units widen independently: a flat series over [0, 450] s keeps its time
// span (0.05 x 450 = 22.5 s margins) while its value span of 0 becomes 0.002, padded by 0.0001.
TEST(ReportWorldToPixel, PaddingWidensEachAxisByItsOwnMinimum)
{
  Bounds b;
  b.include(0, 5);
  b.include(450, 5);
  const Bounds p = b.padded(0.05, 1.0, 0.002);
  EXPECT_DOUBLE_EQ(p.xMin, -22.5);
  EXPECT_DOUBLE_EQ(p.xMax, 472.5);
  EXPECT_NEAR(p.yMin, 5 - 0.001 - 0.0001, 1e-12);
  EXPECT_NEAR(p.yMax, 5 + 0.001 + 0.0001, 1e-12);
}
