// pipeline::run (what `sonarslam run` calls) writes the same files as `sonarslam detect`,
// `slam`, `smooth` and `report` run one after the other on the same rawlog, and concurrent
// runs write what a run alone writes.
//
// Equal means byte-equal, with these exceptions, each normalised before comparing:
// - metrics.json: the wall-clock entries timing.* and smoother{,_oracle}.{seconds,
//   covariance_seconds} are removed (they are measured, not computed);
// - report.md / report.html: the same wall-clock figures where the report lists them (rows
//   naming timing.* or *seconds), blanked;
// - every text file: the result folder's own path (report.md names it, smoother_config.ini
//   says it read its options from FOLDER/config.ini) is replaced by a placeholder.
#include <sonarslam/pipeline/pipeline.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <thread>
#include <unistd.h>

namespace fs = std::filesystem;
using namespace sonarslam;

namespace
{
const std::string kSource = SONARSLAM_SOURCE_DIR;
const std::string kBinary = std::string(SONARSLAM_BINARY_DIR) + "/bin/sonarslam";
const std::string kRawlog = kSource + "/datasets/poles.rawlog";
const std::string kConfig = kSource + "/config/default.ini";

/// A fresh folder for one test, with `leaf` inside it (the report's title names the leaf, so
/// every run compared writes into a folder of the same name). Per process, so that two test
/// runs at once on one machine never share a folder.
std::string freshOut(const std::string& name, const std::string& leaf = "out")
{
  const fs::path dir = fs::temp_directory_path() / ("sonarslam_pipeline_" + std::to_string(::getpid())) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return (dir / leaf).string();
}

std::string contents(const fs::path& path)
{
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

void run(const std::string& arguments)
{
  const std::string line = kBinary + " " + arguments + " > /dev/null 2>&1";
  ASSERT_EQ(std::system(line.c_str()), 0) << line;
}

/// The file's text with its wall-clock figures and its folder's name taken out (see the top
/// of this file).
std::string normalised(const fs::path& path)
{
  const std::string file = path.filename().string();
  std::string text = contents(path);
  const std::string folder = path.parent_path().string();
  for (auto at = text.find(folder); at != std::string::npos; at = text.find(folder, at))
    text.replace(at, folder.size(), "OUT");
  if (file == "metrics.json")
  {
    nlohmann::json metrics = nlohmann::json::parse(text);
    metrics.erase("timing");
    for (const char* solver : {"smoother", "smoother_oracle"})
      if (metrics.contains(solver))
        for (const char* key : {"seconds", "covariance_seconds"}) metrics[solver].erase(key);
    return metrics.dump(2);
  }
  if (file == "report.md" || file == "report.html")
  {
    std::istringstream lines(text);
    std::string out;
    const std::regex clock("timing\\.|seconds");
    for (std::string line; std::getline(lines, line);)
      out += (std::regex_search(line, clock) ? std::string("(wall-clock row)") : line) + "\n";
    return out;
  }
  return text;
}

/// Every file of two folders: the same names, and the same normalised contents.
void expectSameFiles(const std::string& a, const std::string& b)
{
  std::set<std::string> names, others;
  for (const auto& entry : fs::directory_iterator(a)) names.insert(entry.path().filename().string());
  for (const auto& entry : fs::directory_iterator(b)) others.insert(entry.path().filename().string());
  EXPECT_EQ(names, others);
  for (const auto& name : names)
  {
    if (!others.count(name)) continue;
    EXPECT_TRUE(normalised(fs::path(a) / name) == normalised(fs::path(b) / name))
        << name << " differs between " << a << " and " << b;
  }
}
}  // namespace

TEST(Pipeline, RunWritesWhatTheFourSubcommandsWriteOneAfterTheOther)
{
  const std::string together = freshOut("together");
  pipeline::RunRequest request;
  request.rawlogPath = kRawlog;
  request.configPath = kConfig;
  request.outDir = together;
  request.quiet = true;
  const pipeline::RunSummary summary = pipeline::run(request);
  // poles.rawlog is simulated: every estimate has its figures, the smoother's as well.
  EXPECT_GT(summary.steps, 0u);
  EXPECT_TRUE(summary.metrics.trajectory("smoother"));
  EXPECT_TRUE(summary.metrics.number({"rpe_rot_deg_per_m", "smoother"}));

  const std::string apart = freshOut("apart");
  const std::string common = " --config " + kConfig;
  run("detect --rawlog " + kRawlog + " --out " + apart + common);
  run("slam --rawlog " + kRawlog + " --out " + apart + common);
  run("smooth --rawlog " + kRawlog + " --slam " + apart + common);
  run("report --slam " + apart + " --rawlog " + kRawlog);
  // The files of every stage are there (a folder of nothing would compare equal too).
  for (const char* file : {"features.csv", "ekf.tum", "output.tum", "associations.csv",
                           "smoother_oracle.tum", "metrics.json", "report.md", "map.png",
                           "scene.3Dscene"})
    EXPECT_TRUE(fs::exists(fs::path(together) / file)) << file;
  expectSameFiles(together, apart);
}

TEST(Pipeline, TheSmoothersCovariancesDoNotDependOnTheOutputFoldersName)
{
  // The smoother's covariances come from SuiteSparseQR, whose BLAS rounds by the alignment of
  // the arrays it is given; with glibc's 16-byte malloc that alignment moved with the heap's
  // layout, and the name of the output folder (its length) moves the layout. On poles seed 6
  // one name in four gave covariances different in the last bits (and `run` differed from
  // the four subcommands on it). With SuiteSparse's memory on 64-byte boundaries every name
  // gives the same bits. Folder names of 1 to 12 characters, each run a process of its own.
  const std::string dir = freshOut("names", "sim");
  fs::create_directories(dir);
  const std::string rawlog = dir + "/poles6.rawlog";
  run("simulate --scenario " + kSource + "/datasets/scenarios/poles.ini --seed 6 --out " + rawlog);
  std::string first;
  for (std::size_t length = 1; length <= 12; ++length)
  {
    const std::string out = dir + "/" + std::string(length, 'o');
    run("run " + rawlog + " --config " + kConfig + " --out " + out);
    const std::string map = contents(fs::path(out) / "smoothed_map.json");
    ASSERT_FALSE(map.empty());
    if (first.empty())
      first = map;
    else
      EXPECT_TRUE(map == first) << "smoothed_map.json in " << out << " differs from the first";
  }
}

TEST(Pipeline, TwoConcurrentRunsWriteWhatOneRunAloneWrites)
{
  pipeline::RunRequest request;
  request.rawlogPath = kRawlog;
  request.quiet = true;  // built-in defaults
  request.outDir = freshOut("alone");
  pipeline::run(request);
  std::vector<std::string> outs = {freshOut("concurrent_1"), freshOut("concurrent_2")};
  std::vector<std::thread> threads;
  std::vector<std::string> errors(outs.size());
  for (std::size_t i = 0; i < outs.size(); ++i)
    threads.emplace_back([&, i] {
      pipeline::RunRequest mine = request;
      mine.outDir = outs[i];
      try
      {
        pipeline::run(mine);
      }
      catch (const std::exception& e)
      {
        errors[i] = e.what();
      }
    });
  for (auto& thread : threads) thread.join();
  for (std::size_t i = 0; i < outs.size(); ++i)
  {
    EXPECT_EQ(errors[i], "");
    expectSameFiles(request.outDir, outs[i]);
  }
}

TEST(Pipeline, BadRawlogIsAnInputErrorNamingTheFileAndWritesNothing)
{
  const std::string dir = freshOut("bad");
  const std::string rawlog = fs::path(dir).parent_path().string() + "/empty.rawlog";
  std::ofstream(rawlog) << "not a rawlog";
  pipeline::RunRequest request;
  request.rawlogPath = rawlog;
  request.outDir = dir;
  request.quiet = true;
  try
  {
    pipeline::run(request);
    FAIL() << "no error";
  }
  catch (const pipeline::InputError& e)
  {
    EXPECT_NE(std::string(e.what()).find(rawlog), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir));
}

TEST(PipelineSummary, TheOptimumsNeesLineComparesItsErrorWithTheEkfsInTheEkfsCovariance)
{
  // Nothing without the smoother's figures; then the EKF's, the smoother's and the oracle's, and
  // the causal optimum's when it was solved, as the file has them.
  results::Metrics metrics;
  EXPECT_EQ(pipeline::optimumNeesText(metrics), "");
  metrics.document = nlohmann::json::parse(R"({"nees":{"mean":6.8,"in_ekf_covariance":{"ekf":6.78,"smoother":6.004}}})");
  std::string text = pipeline::optimumNeesText(metrics);
  EXPECT_NE(text.find("NEES in the EKF's covariance (3 dof; about 3 for a consistent EKF, at most that for the "
                      "optimum, which knows more): EKF 6.78, smoother 6.00\n"),
            std::string::npos)
      << text;
  EXPECT_NE(pipeline::summaryText(metrics).find(text), std::string::npos);
  metrics.document["nees"]["in_ekf_covariance"]["smoother_oracle"] = 6.92;
  metrics.document["causal_optimum"] = nlohmann::json::parse(
      R"({"nees_in_ekf_covariance":{"ekf":5.5,"smoother_causal":5.25}})");
  text = pipeline::optimumNeesText(metrics);
  EXPECT_NE(text.find("smoother 6.00, smoother with the true associations 6.92; at the causal optimum's steps "
                      "EKF 5.50, causal optimum 5.25\n"),
            std::string::npos)
      << text;
}

TEST(PipelineSummary, TheCausalOptimumLineGivesTheSplitOfTheEkfsDistanceFromTheSmoother)
{
  // causal_optimum over 46 samples every 100 steps: EKF 2.1 mm, causal optimum 2.0 mm, smoother
  // 0.7 mm. The EKF's ratio to the causal optimum is the file's (1.05); causal / smoother is
  // 2.0 / 0.7 = 2.857.
  results::Metrics metrics;
  EXPECT_EQ(pipeline::causalOptimumText(metrics), "");
  metrics.document = nlohmann::json::parse(R"({"causal_optimum":{"every_steps":100,"samples":46,
      "ate_rmse_m":{"ekf":0.0021,"smoother_causal":0.0020,"smoother":0.0007},
      "ekf_over":{"smoother_causal":1.05,"smoother":3.0}}})");
  const std::string text = pipeline::causalOptimumText(metrics);
  EXPECT_NE(text.find("up to each of 46 steps, every 100"), std::string::npos) << text;
  EXPECT_NE(text.find("EKF 0.0021 m, causal optimum 0.0020 m, smoother 0.0007 m"), std::string::npos) << text;
  EXPECT_NE(text.find("EKF / causal optimum 1.05, causal optimum / smoother 2.86"), std::string::npos) << text;
  EXPECT_EQ(text.find("true associations"), std::string::npos) << text;
  EXPECT_NE(pipeline::summaryText(metrics).find(text), std::string::npos);
  // With the oracle's prefixes too.
  metrics.document["causal_optimum"]["ate_rmse_m"]["smoother_oracle_causal"] = 0.0022;
  metrics.document["causal_optimum"]["ekf_over"]["smoother_oracle_causal"] = 0.9545;
  EXPECT_NE(pipeline::causalOptimumText(metrics).find("with the true associations: 0.0022 m; EKF / it 0.95"),
            std::string::npos);
}
