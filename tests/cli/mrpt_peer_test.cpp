// MRPT's stock EKF-SLAM peer lives in a module the program loads only for --baseline
// (src/slam/mrpt_stock_filter.h). Without a loadable module, slam, run and batch stop before
// writing anything, naming the file and dlopen()'s reason. SONARSLAM_MRPT_PEER, when set, is the
// one file tried, which lets these tests point the program at a file that is not there (or is
// not the module) while the build tree's module stays where the program finds it.
#include "cli_runner.h"

#include <gtest/gtest.h>

#include <dlfcn.h>
#include <filesystem>
#include <zlib.h>

using namespace sonarslam::test_support;

namespace
{
CommandResult withPeer(const std::string& module, const std::string& arguments)
{
  return runShell("SONARSLAM_MRPT_PEER='" + module + "' " + std::string(SONARSLAM_BINARY_DIR) +
                  "/bin/sonarslam " + arguments);
}
}  // namespace

TEST(CliMrptPeer, MissingModuleStopsSlamRunAndBatchBeforeAnyOutput)
{
  const auto folder = freshFolder("peer_missing");
  const auto absent = folder + "/absent/libsonarslam_mrpt_peer.so";
  const auto poles = sourcePath("datasets/poles.rawlog");
  const std::pair<const char*, std::string> commands[] = {
      {"slam", "slam --rawlog " + poles + " --baseline mrpt --out " + folder + "/slam"},
      {"run", "run " + poles + " --baseline --out " + folder + "/run"},
      {"batch", "batch " + poles + " --baseline --out " + folder + "/batch"}};
  for (const auto& [name, arguments] : commands)
  {
    const auto result = withPeer(absent, arguments);
    EXPECT_EQ(result.exitCode, 2) << name << ": " << result.output;
    EXPECT_NE(result.output.find(std::string("sonarslam: ") + name + ": "), std::string::npos) << result.output;
    // dlerror()'s words, with the file it could not open.
    EXPECT_NE(result.output.find(absent + ": cannot open shared object file"), std::string::npos)
        << result.output;
    EXPECT_FALSE(std::filesystem::exists(folder + "/" + name)) << name << " wrote its output folder";
  }
}

TEST(CliMrptPeer, ALibraryThatIsNotTheModuleIsRefusedByName)
{
  // zlib's shared library: dlopen() takes it, but it has no sonarslam_mrpt_peer_create.
  Dl_info zlib{};
  ASSERT_NE(::dladdr(reinterpret_cast<void*>(&gzopen), &zlib), 0);
  const std::string notTheModule = zlib.dli_fname;
  ASSERT_NE(notTheModule.find("libz"), std::string::npos) << notTheModule;
  const auto folder = freshFolder("peer_not_module");
  const auto result = withPeer(notTheModule, "slam --rawlog " + sourcePath("datasets/poles.rawlog") +
                                                 " --baseline mrpt --out " + folder + "/slam");
  EXPECT_EQ(result.exitCode, 2) << result.output;
  EXPECT_NE(result.output.find(notTheModule + " is not sonarslam's"), std::string::npos) << result.output;
  EXPECT_NE(result.output.find("sonarslam_mrpt_peer_create"), std::string::npos) << result.output;
  EXPECT_FALSE(std::filesystem::exists(folder + "/slam"));
}

TEST(CliMrptPeer, WithoutTheBaselineTheModuleIsNotNeeded)
{
  // The peer not asked for: a missing module does not matter.
  const auto folder = freshFolder("peer_unused");
  const auto result = withPeer(folder + "/absent.so", "slam --rawlog " + sourcePath("datasets/poles.rawlog") +
                                                          " --out " + folder + "/slam");
  EXPECT_EQ(result.exitCode, 0) << result.output;
  EXPECT_TRUE(std::filesystem::exists(folder + "/slam/ekf.tum"));
  EXPECT_FALSE(std::filesystem::exists(folder + "/slam/mrpt_stock.tum"));
}
