// `sonarslam slam` end to end: the output files are a contract with the smoother and the
// report (names, CSV headers, JSON keys), and bad input exits with status 2.

#include <sonarslam/slam/odometry_noise_options.h>
#include <sonarslam/slam/output_pose_options.h>
#include <sonarslam/slam/slam_options.h>

#include <mrpt/config/CConfigFile.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

namespace fs = std::filesystem;

namespace
{
const std::string kProgram = std::string(SONARSLAM_BINARY_DIR) + "/bin/sonarslam";

std::string read(const fs::path& path)
{
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string firstLine(const fs::path& path)
{
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  return line;
}

int run(const std::string& arguments)
{
  const int status = std::system((kProgram + " " + arguments + " > /dev/null 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// A 400-step piece of home_like simulated once for the whole suite.
class SlamCommand : public ::testing::Test
{
 protected:
  // Prepared once, on the first test, and checked in every test: a failing preparation must
  // fail the tests (gtest reports the tests of a failed SetUpTestSuite as skipped, which ctest
  // counts as passing).
  void SetUp() override
  {
    static const std::string problem = prepare();
    ASSERT_EQ(problem, "") << problem;
  }
  static std::string prepare()
  {
    dir_ = fs::temp_directory_path() / ("sonarslam_slam_command_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    const std::string scenario =
        read(std::string(SONARSLAM_SOURCE_DIR) + "/datasets/scenarios/home_like.ini");
    std::ofstream(dir_ / "short.ini") << std::regex_replace(scenario, std::regex("\nsteps = 0"), "\nsteps = 400");
    if (run("simulate --scenario " + (dir_ / "short.ini").string() + " --out " +
            (dir_ / "short.rawlog").string()) != 0)
      return "sonarslam simulate failed on the 400-step home_like";
    if (run("slam --rawlog " + (dir_ / "short.rawlog").string() + " --config " +
            SONARSLAM_SOURCE_DIR + "/config/default.ini --out " + (dir_ / "out").string() +
            " --baseline mrpt") != 0)
      return "sonarslam slam --baseline mrpt failed on the 400-step home_like";
    return "";
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  static fs::path out(const std::string& name) { return dir_ / "out" / name; }
  static fs::path dir_;
};
fs::path SlamCommand::dir_;
}  // namespace

TEST_F(SlamCommand, WritesEveryFileWithItsContractHeader)
{
  for (const char* name : {"odometry.tum", "ekf.tum", "output.tum", "ground_truth.tum", "mrpt_stock.tum",
                           "map.json", "metrics.json", "config.ini", "nees.csv"})
    EXPECT_TRUE(fs::is_regular_file(out(name))) << name;
  EXPECT_EQ(firstLine(out("associations.csv")), "step,time,landmark_id,type,z0,z1,r00,r01,r11,initialised");
  EXPECT_EQ(firstLine(out("innovations.csv")), "step,time,landmark_id,type,nu0,nu1,bound0,bound1,components,bound0_alone,bound1_alone");
  EXPECT_EQ(firstLine(out("ekf_covariance.csv")), "step,time,pxx,pxy,pxt,pyy,pyt,ptt");
}

TEST_F(SlamCommand, MetricsHaveTheIssuesKeys)
{
  const auto m = nlohmann::json::parse(read(out("metrics.json")));
  for (const char* who : {"odometry", "ekf", "output", "mrpt_stock"})
  {
    for (const char* axis : {"x_mm", "y_mm", "theta_deg"})
      EXPECT_TRUE(m["final_pose_error"][who][axis].is_number()) << who << " " << axis;
    EXPECT_TRUE(m["ate_rmse_m"][who].is_number()) << who;
  }
  EXPECT_TRUE(m["rpe_per_m"]["odometry"].is_number());
  EXPECT_TRUE(m["rpe_per_m"]["ekf"].is_number());
  EXPECT_TRUE(m["rpe_per_m"]["output"].is_number());
  EXPECT_EQ(m["output_pose"]["correction"], "bounded_rate");
  EXPECT_TRUE(m["output_pose"]["resets"].is_number());
  EXPECT_TRUE(m["innovation"].contains("within_2sigma"));  // null without feature updates (below)
  {
    // The fraction counts the features' components only: a raw reading (components = 1) is
    // used only inside its 1-dof gate (1.96 sigma), inside 2 sigma by construction, and is
    // counted apart, with the root mean square of its innovation / sigma per landmark type.
    // Recomputed from innovations.csv. default.ini updates walls and points with readings (a
    // cylinder thicker than point_readings_max_radius_m with its features: none on this log),
    // so the features' fraction is null, not 0.
    std::ifstream csv(out("innovations.csv"));
    std::string row;
    std::getline(csv, row);  // header: step,time,landmark_id,type,nu0,nu1,bound0,bound1,components,...
    std::size_t components = 0, inside = 0;
    std::map<std::string, std::pair<std::size_t, double>> readings;  // type -> count, sum z^2
    std::map<std::string, std::pair<std::size_t, std::size_t>> alone;  // type -> components, inside
    std::map<std::string, double> readingsAlone;                        // type -> sum z^2 alone
    while (std::getline(csv, row))
    {
      std::vector<std::string> f;
      std::stringstream cells(row);
      for (std::string c; std::getline(cells, c, ',');) f.push_back(c);
      ASSERT_EQ(f.size(), 11u) << row;
      for (int k = 0; k < std::stoi(f[8]); ++k)
      {
        // Alone, without the correlation counts, a bound is never wider than the update's.
        EXPECT_LE(std::stod(f[9 + k]), std::stod(f[6 + k]) * (1 + 1e-12)) << row;
        ++alone[f[3]].first;
        alone[f[3]].second += std::abs(std::stod(f[4 + k])) <= std::stod(f[9 + k]);
      }
      if (f[8] == "1")
      {
        EXPECT_LE(std::abs(std::stod(f[4])), std::stod(f[6])) << "a reading outside 2 sigma: " << row;
        const double z = 2 * std::stod(f[4]) / std::stod(f[6]);
        auto& [count, z2] = readings[f[3]];
        ++count;
        z2 += z * z;
        const double zAlone = 2 * std::stod(f[4]) / std::stod(f[9]);
        readingsAlone[f[3]] += zAlone * zAlone;
        continue;
      }
      for (int k = 0; k < 2; ++k, ++components) inside += std::abs(std::stod(f[4 + k])) <= std::stod(f[6 + k]);
    }
    ASSERT_EQ(readings.size(), 2u) << "both points and walls updated by readings";
    EXPECT_EQ(m["innovation"]["reading_updates"].get<std::size_t>(),
              readings["point"].first + readings["line"].first);
    for (const auto& [type, key] : {std::pair{"point", "points"}, std::pair{"line", "lines"}})
    {
      const auto& [count, z2] = readings[type];
      EXPECT_NEAR(m["innovation"]["reading_rms_normalised"][key].get<double>(), std::sqrt(z2 / double(count)),
                  1e-9)
          << type;
      EXPECT_NEAR(m["innovation"]["reading_rms_alone"][key].get<double>(),
                  std::sqrt(readingsAlone[type] / double(count)), 1e-9)
          << type;
    }
    // A consistent filter's, at the default gates: a normal kept inside +-1.96 sigma (points,
    // point_reading_chi2_probability 0.95) and +-2.58 sigma (walls, reading_chi2_probability 0.99).
    EXPECT_NEAR(m["innovation"]["reading_rms_alone_if_consistent"]["points"].get<double>(), 0.8711, 1e-4);
    EXPECT_NEAR(m["innovation"]["reading_rms_alone_if_consistent"]["lines"].get<double>(), 0.9616, 1e-4);
    for (const auto& [type, key] : {std::pair{"point", "points"}, std::pair{"line", "lines"}})
      EXPECT_NEAR(m["innovation"]["within_2sigma_alone"][key].get<double>(),
                  double(alone[type].second) / double(alone[type].first), 1e-12)
          << type;
    EXPECT_EQ(components, 0u);
    EXPECT_TRUE(m["innovation"]["within_2sigma"].is_null());
  }
  for (const char* key : {"mean", "lower_bound_95", "upper_bound_95"}) EXPECT_TRUE(m["nees"][key].is_number()) << key;
  EXPECT_TRUE(m["landmarks"]["points"].is_number());
  EXPECT_TRUE(m["landmarks"]["lines"].is_number());
  EXPECT_TRUE(m["associations"].is_object());
  EXPECT_TRUE(m["timing"]["ms_per_step"].is_number());
  EXPECT_TRUE(m["config"]["slam"].is_object());
  EXPECT_EQ(m["steps"].get<int>(), 400);
}

TEST_F(SlamCommand, WallCoverageIsGivenAnchoredAndAligned)
{
  // The log embeds its scenario, so the wall stretches the robot drove along are scored twice:
  // with the map anchored at the start pose and after the ATE's alignment. Each count plus its
  // list of unmapped stretches is the number of stretches; and on this short log the EKF is
  // within millimetres of the truth (the alignment is nearly the identity), so both frames must
  // agree on every stretch.
  const auto walls = nlohmann::json::parse(read(out("metrics.json")))["walls"];
  ASSERT_TRUE(walls.is_object());
  const auto stretches = walls["stretches"].get<std::size_t>();
  ASSERT_GT(stretches, 0u);
  EXPECT_EQ(walls["mapped"].get<std::size_t>() + walls["unmapped"].size(), stretches);
  EXPECT_EQ(walls["aligned"]["mapped"].get<std::size_t>() + walls["aligned"]["unmapped"].size(), stretches);
  EXPECT_EQ(walls["aligned"]["unmapped"], walls["unmapped"]);
  // And a third time by the landmarks' own readings placed at the true poses (default.ini
  // updates walls with readings, so there are some).
  EXPECT_EQ(walls["by_readings"]["mapped"].get<std::size_t>() + walls["by_readings"]["unmapped"].size(),
            stretches);
  EXPECT_GT(walls["by_readings"]["line_readings"].get<std::size_t>(), 0u);
  // The line extents' agreement counts every map line, and its extent length is the sum of the
  // map's extents (lengths do not change with the frame), to the metrics' 1 cm rounding; the
  // part on no true face is a part of it.
  const auto map = nlohmann::json::parse(read(out("map.json")))["landmarks"];
  std::size_t lines = 0;
  double length = 0;
  for (const auto& l : map)
    if (l["type"] == "line")
    {
      ++lines;
      const auto& e = l["extent"];
      length += std::hypot(e[1][0].get<double>() - e[0][0].get<double>(),
                           e[1][1].get<double>() - e[0][1].get<double>());
    }
  const auto& extents = walls["line_extents"];
  EXPECT_EQ(extents["lines"].get<std::size_t>(), lines);
  EXPECT_NEAR(extents["extent_m"].get<double>(), length, 0.006);
  EXPECT_GE(extents["off_faces_m"].get<double>(), 0.0);
  EXPECT_LE(extents["off_faces_m"].get<double>(), extents["extent_m"].get<double>());
  EXPECT_LE(extents["aligned"]["off_faces_m"].get<double>(), extents["extent_m"].get<double>());
}

TEST_F(SlamCommand, MapAndAssociationsAgree)
{
  const auto map = nlohmann::json::parse(read(out("map.json")))["landmarks"];
  ASSERT_FALSE(map.empty());
  std::set<int> ids;
  for (const auto& l : map)
  {
    ids.insert(l["id"].get<int>());
    EXPECT_EQ(l["params"].size(), 2u);
    EXPECT_EQ(l["covariance"].size(), 2u);
    EXPECT_EQ(l["covariance"][0][1].get<double>(), l["covariance"][1][0].get<double>());
    EXPECT_EQ(l.contains("extent"), l["type"] == "line");
    EXPECT_GE(l["observations"].get<int>(), 1);
  }
  // Every landmark was created by exactly one row with initialised = 1, and every row names
  // a landmark of the map.
  std::ifstream csv(out("associations.csv"));
  std::string line;
  std::getline(csv, line);
  std::map<int, int> created;
  while (std::getline(csv, line))
  {
    std::vector<std::string> cells;
    std::stringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
    ASSERT_EQ(cells.size(), 10u) << line;
    const int id = std::stoi(cells[2]);
    EXPECT_TRUE(ids.count(id)) << line;
    created[id] += std::stoi(cells[9]);
  }
  for (int id : ids) EXPECT_EQ(created[id], 1) << "landmark " << id;
}

TEST_F(SlamCommand, EffectiveConfigurationReadsBackStrictly)
{
  // The smoother and the report rebuild the odometry noise model from config.ini: it must be
  // a complete, strictly readable configuration.
  mrpt::config::CConfigFile config(out("config.ini").string());
  sonarslam::slam::SlamOptions slam;
  sonarslam::slam::OdometryNoiseOptions noise;
  EXPECT_NO_THROW(slam.loadFromConfigFile(config, "slam"));
  EXPECT_NO_THROW(noise.loadFromConfigFile(config, "odometry_noise"));
  sonarslam::slam::OutputPoseOptions output;
  EXPECT_NO_THROW(output.loadFromConfigFile(config, "output_pose"));
  EXPECT_TRUE(config.keyExists("output_pose", "max_correction_m_per_m"));
  for (const char* key : sonarslam::slam::kOdometrySigmaKeys)
    EXPECT_TRUE(config.keyExists("odometry_noise", key)) << key;
  EXPECT_TRUE(config.keyExists("odometry_noise", "growth"));
}

TEST_F(SlamCommand, BadInputExitsWithStatusTwo)
{
  std::ofstream(dir_ / "typo.ini") << "[slam]\nconfirmation = 2\n";
  EXPECT_EQ(run("slam --rawlog " + (dir_ / "short.rawlog").string() + " --config " + (dir_ / "typo.ini").string() +
                " --out " + (dir_ / "bad").string()),
            2);
  std::ofstream(dir_ / "broken.rawlog") << "not a rawlog";
  EXPECT_EQ(run("slam --rawlog " + (dir_ / "broken.rawlog").string() + " --out " + (dir_ / "bad").string()), 2);
}

TEST(SlamCommandOutputPose, OnHomeLikeItKeepsTheOdometrysRpeAndFollowsTheEkf)
{
  // The committed home_like log (issue 12 item 5): the EKF's corrections come as jumps (39 mm
  // and 1.1 degrees at step 785 on seed 1), so its RPE per metre is worse than the odometry's
  // (0.0044 against 0.0036 with cylinder landmarks; 0.0057 with points). The output pose takes
  // them in at 0.5 mm and 0.2 degrees per metre (config/default.ini): on this log its RPE is
  // 0.0032 and its ATE 9.5 mm against the EKF's 6.9 mm and the odometry's 74 mm (seeds 1-10,
  // points: RPE 0.90 x the odometry's, ATE 1.5 x the EKF's, medians; docs/ekf-slam.md "Output pose").
  // Bounds: the output's RPE at most 5 % above the
  // odometry's; its ATE at most twice the EKF's and a quarter of the odometry's (a robot on it
  // is not lost as on odometry). With correction = immediate the output is the EKF's pose and
  // the RPE bound fails.
  // Lines as every update independent (line_correlation_travel_m = 0, the default before
  // session 7): counting a wall's sightings within 0.5 m as one took this log's EKF RPE to
  // 0.0032, below the odometry's, and left no jumps to bound here.
  const fs::path dir = fs::temp_directory_path() / ("sonarslam_output_pose_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string defaults = read(fs::path(SONARSLAM_SOURCE_DIR) / "config" / "default.ini");
  // Walls by line features, as before session 8: with default.ini's wall readings this log's
  // EKF RPE is 0.0037, below the odometry's 0.0043, and there are no jumps to bound either.
  // Session 17 (the filter's frame at the start position) took the features' jumps at the
  // current estimate away too (EKF RPE 0.0036 against the odometry's 0.0036); at first
  // estimates they stay (0.0081, the output 0.0032).
  std::string independentLines = std::regex_replace(
      defaults, std::regex("\nline_correlation_travel_m = [0-9.]+\n"), "\nline_correlation_travel_m = 0\n");
  independentLines = std::regex_replace(independentLines, std::regex("\nline_updates = readings\n"),
                                        "\nline_updates = features\n");
  // And points by their features, whatever default.ini takes.
  independentLines = std::regex_replace(independentLines, std::regex("\npoint_updates = [a-z]+\n"),
                                        "\npoint_updates = features\n");
  ASSERT_EQ(std::count(independentLines.begin(), independentLines.end(), '\n'),
            std::count(defaults.begin(), defaults.end(), '\n'));
  ASSERT_NE(independentLines.find("\nline_updates = features\n"), std::string::npos);
  ASSERT_NE(independentLines.find("\nline_correlation_travel_m = 0\n"), std::string::npos);
  ASSERT_NE(independentLines.find("\npoint_updates = features\n"), std::string::npos);
  std::ofstream(dir / "independent_lines.ini") << independentLines;
  ASSERT_EQ(run("slam --rawlog " + std::string(SONARSLAM_SOURCE_DIR) + "/datasets/home_like.rawlog --config " +
                (dir / "independent_lines.ini").string() + " --out " + (dir / "out").string()),
            0);
  const auto m = nlohmann::json::parse(read(dir / "out" / "metrics.json"));
  const double odometryRpe = m["rpe_per_m"]["odometry"], ekfRpe = m["rpe_per_m"]["ekf"];
  const double outputRpe = m["rpe_per_m"]["output"];
  const double odometryAte = m["ate_rmse_m"]["odometry"], ekfAte = m["ate_rmse_m"]["ekf"];
  const double outputAte = m["ate_rmse_m"]["output"];
  EXPECT_GT(ekfRpe, 1.2 * odometryRpe);  // the jumps are there (else the bound proves nothing)
  EXPECT_LE(outputRpe, 1.05 * odometryRpe) << "EKF " << ekfRpe;
  EXPECT_LE(outputAte, 2.0 * ekfAte);
  EXPECT_LE(outputAte, 0.25 * odometryAte);
  EXPECT_EQ(m["output_pose"]["resets"].get<int>(), 0);  // no gap near 0.5 m or 10 degrees here
  // One output pose per step, at the EKF's times.
  const std::string ekf = read(dir / "out" / "ekf.tum"), output = read(dir / "out" / "output.tum");
  EXPECT_EQ(std::count(output.begin(), output.end(), '\n'), std::count(ekf.begin(), ekf.end(), '\n'));
  EXPECT_EQ(firstLine(dir / "out" / "output.tum"), firstLine(dir / "out" / "ekf.tum"));  // both start there
  fs::remove_all(dir);
}
