// Options: strict INI reading, defaults equal config/default.ini, the ablation configs switch
// exactly the improvements they are named after.
#include <gtest/gtest.h>
#include <sonarslam/core/option_reader.h>
#include <sonarslam/detect/feature_detector.h>

#include <mrpt/config/CConfigFile.h>
#include <mrpt/config/CConfigFileMemory.h>

#include <string>

using namespace sonarslam;
using namespace sonarslam::detect;

namespace
{
std::string saved(const DetectorOptions& options)
{
  mrpt::config::CConfigFileMemory memory;
  options.saveTo(memory);
  std::string text;
  memory.getContent(text);
  return text;
}

DetectorOptions load(const std::string& iniText)
{
  mrpt::config::CConfigFileMemory memory(iniText);
  return DetectorOptions::fromConfig(memory);
}

DetectorOptions loadFile(const std::string& name)
{
  mrpt::config::CConfigFile file(std::string(SONARSLAM_SOURCE_DIR) + "/config/" + name);
  return DetectorOptions::fromConfig(file);
}
}  // namespace

TEST(DetectOptions, DefaultsInCodeEqualConfigDefaultIni)
{
  EXPECT_EQ(saved(loadFile("default.ini")), saved(DetectorOptions{}));
}

TEST(DetectOptions, SaveThenLoadRoundTrips)
{
  DetectorOptions options;
  options.tbf.thetaT = degToRad(25.0);
  options.tbf.windowUpdate = WindowUpdateRule::SensorDisplacement;
  options.tbf.estimate = PointEstimateMethod::LeastSquares;
  options.tbf.reflectorRadiusStd = 0.07;
  options.wallRejection.enabled = false;
  options.line.fit = LineFitMethod::Centerline;
  EXPECT_EQ(saved(load(saved(options))), saved(options));
  options.line.fit = LineFitMethod::Hybrid;
  EXPECT_EQ(load(saved(options)).line.fit, LineFitMethod::Hybrid);
}

TEST(DetectOptions, UnknownKeysAndBadValuesAreErrorsNamingTheKey)
{
  auto failsWith = [](const std::string& ini, const std::string& expected) {
    try
    {
      load(ini);
      ADD_FAILURE() << "accepted: " << ini;
    }
    catch (const ConfigError& e)
    {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  };
  failsWith("[tbf]\ntheta_t_dg = 10\n", "theta_t_dg");
  failsWith("[tbf]\ntheta_t_deg = 120\n", "theta_t_deg");
  failsWith("[tbf]\nwindow_update = rbot\n", "window_update");
  failsWith("[tbf]\nwindow_size = 0\n", "window_size");
  failsWith("[tbf]\nreflector_radius_std_m = -0.01\n", "reflector_radius_std_m");
  failsWith("[wall_rejection]\nrange_tolerance_m = -1\n", "range_tolerance_m");
  failsWith("[line_detector]\nfit = hough\n", "fit");
  failsWith("[line_detector]\nenabled = maybe\n", "enabled");
}

TEST(DetectOptions, AblationConfigsSwitchOneImprovementAtATime)
{
  // The paper's ablation, one row per file: improvements 1 (stable intersections),
  // 2 (window by robot displacement) and 3 (wall rejection) switched on one after the other.
  struct Row
  {
    const char* file;
    bool stable, robotWindow, wallRejection;
  };
  for (const Row& row : {Row{"tbf_original.ini", false, false, false},
                         Row{"tbf_stable.ini", true, false, false},
                         Row{"tbf_stable_window.ini", true, true, false},
                         Row{"default.ini", true, true, true}})
  {
    const auto options = loadFile(row.file);
    EXPECT_EQ(options.tbf.stableIntersections, row.stable) << row.file;
    EXPECT_EQ(options.tbf.windowUpdate == WindowUpdateRule::RobotDisplacement, row.robotWindow)
        << row.file;
    EXPECT_EQ(options.wallRejection.enabled, row.wallRejection) << row.file;
  }
  const auto original = loadFile("tbf_original.ini");
  const auto full = loadFile("default.ini");
  EXPECT_TRUE(full.line.enabled);
  // Everything else is shared, so a row of the ablation differs from the next in one switch.
  EXPECT_EQ(original.tbf.thetaT, full.tbf.thetaT);
  EXPECT_EQ(original.tbf.windowSize, full.tbf.windowSize);
  EXPECT_EQ(original.tbf.minIntersections, full.tbf.minIntersections);
  EXPECT_EQ(original.tbf.clusterGate, full.tbf.clusterGate);
  EXPECT_EQ(original.tbf.minDisplacement, full.tbf.minDisplacement);
}
