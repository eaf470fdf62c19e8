#include <sonarslam/results/landmark.h>

#include <gtest/gtest.h>

#include <stdexcept>

using namespace sonarslam::results;

// The words are those of map.json / associations.csv: each type reads back as itself and
// anything else (including case variants) is an error.
TEST(ResultsLandmark, TypeWordsRoundTrip)
{
  EXPECT_EQ(toString(LandmarkType::Point), "point");
  EXPECT_EQ(toString(LandmarkType::Line), "line");
  EXPECT_EQ(parseLandmarkType("point"), LandmarkType::Point);
  EXPECT_EQ(parseLandmarkType("line"), LandmarkType::Line);
  EXPECT_THROW(parseLandmarkType("Line"), std::invalid_argument);
  EXPECT_THROW(parseLandmarkType(""), std::invalid_argument);
}
