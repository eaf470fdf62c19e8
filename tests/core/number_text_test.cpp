#include <gtest/gtest.h>
#include <sonarslam/core/number_text.h>

using sonarslam::parseNumber;

TEST(NumberText, WholeWordMustBeAFiniteNumber)
{
  EXPECT_EQ(parseNumber("1.5"), 1.5);
  EXPECT_EQ(parseNumber(" -2e-3"), -2e-3);  // leading blanks are what stod skips
  EXPECT_FALSE(parseNumber("1.5m"));        // a unit glued on is a typo, not 1.5
  EXPECT_FALSE(parseNumber("abc"));
  EXPECT_FALSE(parseNumber(""));
  EXPECT_FALSE(parseNumber("nan"));
  EXPECT_FALSE(parseNumber("inf"));
}
