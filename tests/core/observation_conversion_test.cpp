#include <gtest/gtest.h>
#include <mrpt/obs/CObservationRange.h>
#include <sonarslam/core/angle.h>
#include <sonarslam/core/observation_conversion.h>

#include <limits>

using namespace sonarslam;

namespace
{
mrpt::obs::CObservationRange threeSonars(float a, float b, float c)
{
  mrpt::obs::CObservationRange obs;
  obs.sensorLabel = "SONAR";
  obs.sensorConeApperture = static_cast<float>(degToRad(22.5));
  obs.minSensorDistance = 0.15f;
  obs.maxSensorDistance = 5.0f;
  const float ranges[] = {a, b, c};
  for (int i = 0; i < 3; ++i)
  {
    mrpt::obs::CObservationRange::TMeasurement m;
    m.sensorID = static_cast<uint16_t>(10 + i);
    m.sensorPose = mrpt::math::TPose3D(0.2, 0, 0, degToRad(-22.5 + 22.5 * i), 0, 0);
    m.sensedDistance = ranges[i];
    obs.sensedData.push_back(m);
  }
  return obs;
}
}  // namespace

TEST(ObservationConversion, RoundTripKeepsRangesAndNoEcho)
{
  const auto obs = threeSonars(1.25f, 0.0f, 5.0f);  // 0 = no echo, max range = no echo
  const auto ring = ringFromObservation(obs);
  const SonarScan scan = scanFromObservation(obs, ring);
  ASSERT_EQ(scan.ranges.size(), 3u);
  EXPECT_NEAR(*scan.ranges[*ring->indexOfId(10)], 1.25, 1e-6);
  EXPECT_FALSE(scan.hasEcho(*ring->indexOfId(11)));
  EXPECT_FALSE(scan.hasEcho(*ring->indexOfId(12)));
  mrpt::obs::CObservationRange back;
  scanToObservation(scan, back);
  EXPECT_TRUE(ringFromObservation(back)->sameGeometryAs(*ring));
  // Hardware convention: no echo written as the maximum range, read back as no echo.
  mrpt::obs::CObservationRange atMax;
  scanToObservation(scan, atMax, ring->maxRange());
  for (const auto& m : atMax.sensedData)
  {
    if (m.sensorID != 10)
    {
      EXPECT_FLOAT_EQ(m.sensedDistance, 5.0f);
    }
  }
  const SonarScan again = scanFromObservation(atMax, ringFromObservation(atMax));
  EXPECT_EQ(again.echoCount(), 1u);
}

TEST(ObservationConversion, RejectsNaNAndNegativeRangesNamingTheSensor)
{
  const auto nanObs = threeSonars(1.0f, std::numeric_limits<float>::quiet_NaN(), 1.0f);
  try
  {
    scanFromObservation(nanObs, ringFromObservation(nanObs));
    FAIL() << "NaN range accepted";
  }
  catch (const std::invalid_argument& e)
  {
    EXPECT_NE(std::string(e.what()).find("sonar id 11"), std::string::npos) << e.what();
  }
  const auto negative = threeSonars(1.0f, 1.0f, -0.5f);
  EXPECT_THROW(scanFromObservation(negative, ringFromObservation(negative)), std::invalid_argument);
}

TEST(ObservationConversion, RejectsMissingSensorPoses)
{
  auto obs = threeSonars(1, 1, 1);
  for (auto& m : obs.sensedData) m.sensorPose = mrpt::math::TPose3D();  // never set
  EXPECT_THROW(ringFromObservation(obs), std::invalid_argument);
}
