// Every enum option's table (core/enum_names.h): distinct words, each value once, and
// every value written by saveToConfigFile reads back as itself through OptionReader.
#include <gtest/gtest.h>
#include <mrpt/config/CConfigFileMemory.h>
#include <sonarslam/core/option_reader.h>
#include <sonarslam/core/ring_timing.h>
#include <sonarslam/core/sonar_readings.h>
#include <sonarslam/detect/arc_window.h>
#include <sonarslam/detect/line_detector.h>
#include <sonarslam/detect/tbf_options.h>
#include <sonarslam/sim/physics_options.h>
#include <sonarslam/slam/mrpt_stock_baseline.h>
#include <sonarslam/slam/output_pose.h>
#include <sonarslam/slam/slam_options.h>
#include <sonarslam/smooth/smoother_options.h>

#include <set>
#include <string>

using namespace sonarslam;

namespace
{
template <typename Enum, std::size_t N>
void checkTable(const EnumNames<Enum, N>& names, const char* what)
{
  std::set<std::string> words;
  std::set<int> values;
  for (const auto& name : names)
  {
    EXPECT_TRUE(words.insert(name.word).second) << what << ": word '" << name.word << "' twice";
    EXPECT_TRUE(values.insert(static_cast<int>(name.value)).second) << what << ": a value twice";
    EXPECT_EQ(toString(name.value, names), name.word) << what;
    // Through an INI file, as the options' loaders read it.
    const mrpt::config::CConfigFileMemory config("[s]\nkey = " + std::string(name.word) + "\n");
    OptionReader in(config, "s");
    const Enum other = names[(&name - names.data() + 1) % N].value;  // a different default
    EXPECT_EQ(in.choice("key", N > 1 ? other : name.value, names), name.value) << what;
  }
  // The enums number their values 0..N-1: a table of N distinct values covers them all.
  for (std::size_t v = 0; v < N; ++v)
    EXPECT_EQ(values.count(static_cast<int>(v)), 1u) << what << ": value " << v << " unnamed";
}
}  // namespace

TEST(EnumNames, EveryOptionTableNamesEachValueOnce)
{
  checkTable(kRingFiringNames, "[ring_timing] firing");
  checkTable(kRepeatedReadingsNames, "[input] repeated_readings");
  checkTable(detect::kWindowUpdateRuleNames, "[tbf] window_update");
  checkTable(detect::kPointEstimateMethodNames, "[tbf] position_estimate");
  checkTable(detect::kLineFitMethodNames, "[line_detector] fit");
  checkTable(detect::kLineExtentNames, "[line_detector] extent");
  checkTable(sim::kNoEchoConventionNames, "[physics] no_echo");
  checkTable(slam::kJacobianPointNames, "[slam] jacobians");
  checkTable(slam::kUpdateMethodNames, "[slam] update_method");
  checkTable(slam::kPointUpdatesNames, "[slam] point_updates");
  checkTable(slam::kOutputCorrectionNames, "[output_pose] correction");
  checkTable(slam::kStockAssociationNames, "[slam_mrpt_baseline] association_method");
  checkTable(smooth::kRobustLossNames, "[smoother] loss");
  checkTable(smooth::kLinearSolverNames, "[smoother] linear_solver");
}
