// Localisation on a saved map (issue 10, item 6): `sonarslam slam --map map.json --localize`
// (SlamRun::startFromMap, the path loadMap(path, true) takes too). home_like is mapped with
// the committed log (seed 1); another seed's log of the same scenario then runs on that map
// frozen. Simulated logs start their odometry at the true start, so both runs' map frames are
// the world frame and the second robot starts at its known pose in the map.
//
// Expected: the map is not changed (no landmark added, every parameter and covariance as
// saved); the localisation ATE is at most twice the mapping run's (the goal), and
// below that of mapping the same seed's log from scratch (the map is what helps).

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sys/wait.h>
#include <unistd.h>

namespace
{
const std::string kSonarslam = std::string(SONARSLAM_BINARY_DIR) + "/bin/sonarslam";
const std::string kSource = SONARSLAM_SOURCE_DIR;

nlohmann::json readJson(const std::string& path)
{
  nlohmann::json j;
  std::ifstream(path) >> j;
  return j;
}

void run(const std::string& arguments, const std::string& dir)
{
  const std::string command = kSonarslam + " " + arguments + " > " + dir + "/log.txt 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
}
}  // namespace

TEST(FacadeLocalization, AnotherSeedLocalisesOnTheSavedHomeLikeMap)
{
  const auto root = std::filesystem::temp_directory_path() /
                    ("sonarslam_localize_" + std::to_string(::getpid()));
  std::filesystem::remove_all(root);
  std::filesystem::create_directories(root);
  const std::string dir = root.string();
  run("slam --rawlog " + kSource + "/datasets/home_like.rawlog --out " + dir + "/mapping", dir);
  run("simulate --scenario " + kSource + "/datasets/scenarios/home_like.ini --seed 7 --out " +
          dir + "/seed7.rawlog",
      dir);
  run("slam --rawlog " + dir + "/seed7.rawlog --map " + dir + "/mapping/map.json --localize --out " +
          dir + "/localising",
      dir);
  run("slam --rawlog " + dir + "/seed7.rawlog --out " + dir + "/seed7_mapping", dir);

  const auto mapping = readJson(dir + "/mapping/metrics.json");
  const auto localising = readJson(dir + "/localising/metrics.json");
  const auto fromScratch = readJson(dir + "/seed7_mapping/metrics.json");
  const double mappingAte = mapping["ate_rmse_m"]["ekf"];
  const double localisingAte = localising["ate_rmse_m"]["ekf"];
  const double scratchAte = fromScratch["ate_rmse_m"]["ekf"];
  RecordProperty("mapping_ate_m", std::to_string(mappingAte));
  RecordProperty("localisation_ate_m", std::to_string(localisingAte));
  EXPECT_LE(localisingAte, 2.0 * mappingAte);
  EXPECT_LT(localisingAte, scratchAte);
  EXPECT_TRUE(localising["start_map"]["localize"].get<bool>());

  // Frozen: nothing added, nothing moved.
  EXPECT_EQ(localising["associations"]["points_initialised"], 0);
  EXPECT_EQ(localising["associations"]["lines_initialised"], 0);
  EXPECT_GT(localising["associations"]["point_updates"].get<int>() +
                localising["associations"]["line_updates"].get<int>(),
            0);  // the map was seen and used
  const auto saved = readJson(dir + "/mapping/map.json")["landmarks"];
  const auto after = readJson(dir + "/localising/map.json")["landmarks"];
  ASSERT_EQ(after.size(), saved.size());
  for (std::size_t k = 0; k < saved.size(); ++k)
  {
    EXPECT_EQ(after[k]["params"], saved[k]["params"]) << "landmark " << k;
    EXPECT_EQ(after[k]["covariance"], saved[k]["covariance"]) << "landmark " << k;
  }
  std::filesystem::remove_all(root);
}

TEST(FacadeLocalization, AMapThatIsNoMapIsAUsageErrorNamingTheFile)
{
  const auto root = std::filesystem::temp_directory_path() /
                    ("sonarslam_localize_bad_" + std::to_string(::getpid()));
  std::filesystem::create_directories(root);
  const std::string map = (root / "map.json").string();
  std::ofstream(map) << "{\"landmarks\": [{\"id\": 0, \"type\": \"point\"}]}";
  const std::string out = (root / "out").string();
  const std::string command = kSonarslam + " slam --rawlog " + kSource +
                              "/datasets/poles.rawlog --map " + map + " --localize --out " + out +
                              " > " + (root / "log.txt").string() + " 2>&1";
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);
  std::ifstream log(root / "log.txt");
  const std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("sonarslam: slam: --map: " + map), std::string::npos) << text;
  EXPECT_FALSE(std::filesystem::exists(out + "/ekf.tum"));  // nothing written
  std::filesystem::remove_all(root);
}
