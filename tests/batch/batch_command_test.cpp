// `sonarslam batch` and `sonarslam batch-merge` run as a user runs them, on tiny simulated logs
// (tests/batch/tiny_poles.ini: 60 steps each, one seed per log).

#include "cli_runner.h"

#include <sonarslam/batch/inputs.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

using namespace sonarslam::test_support;
namespace fs = std::filesystem;

namespace
{
std::string readFile(const fs::path& path)
{
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// A folder of `count` tiny simulated logs t1 ... tN (seeds 1 ... N), made once and shared by
/// the tests (keyed by the scenario's hash; made in a temporary folder and renamed into place,
/// so that tests running at the same time never see half of it).
std::string tinyLogs(int count)
{
  const auto scenario = sourcePath("tests/batch/tiny_poles.ini");
  const fs::path folder = fs::path(SONARSLAM_BINARY_DIR) / "test_data" /
                          ("batch_tiny_" + std::to_string(count) + "_" +
                           sonarslam::batch::fileHash(scenario).substr(0, 8));
  if (fs::is_directory(folder)) return folder.string();
  const fs::path making = folder.string() + ".making" + std::to_string(::getpid());
  fs::create_directories(making);
  for (int seed = 1; seed <= count; ++seed)
  {
    const auto result = runSonarslam("simulate --scenario " + scenario + " --seed " +
                                     std::to_string(seed) + " --out " +
                                     (making / ("t" + std::to_string(seed) + ".rawlog")).string());
    EXPECT_EQ(result.exitCode, 0) << result.output;
  }
  std::error_code error;
  fs::rename(making, folder, error);
  if (error) fs::remove_all(making);  // another test made it first: the same logs
  return folder.string();
}

/// batch.csv without the timing column (seconds), and with `skipped` read as `ok` when
/// `skippedIsOk` (a resumed batch against an uninterrupted one).
std::string withoutTiming(const std::string& csv, bool skippedIsOk = false)
{
  std::istringstream lines(csv);
  std::string out;
  for (std::string line; std::getline(lines, line);)
  {
    std::vector<std::string> cells;
    std::stringstream cellStream(line);
    for (std::string cell; std::getline(cellStream, cell, ',');) cells.push_back(cell);
    if (cells.size() > 5) cells.erase(cells.begin() + 5);  // seconds
    if (skippedIsOk && cells.size() > 2 && cells[2] == "skipped") cells[2] = "ok";
    for (std::size_t i = 0; i < cells.size(); ++i) out += (i ? "," : "") + cells[i];
    out += "\n";
  }
  return out;
}

/// Whether two JSON files hold the same keys and values, numbers equal to `relative` of their
/// size.
::testing::AssertionResult sameJsonNumbers(const fs::path& a, const fs::path& b, double relative)
{
  const auto x = nlohmann::json::parse(readFile(a), nullptr, false).flatten();
  const auto y = nlohmann::json::parse(readFile(b), nullptr, false).flatten();
  if (x.size() != y.size()) return ::testing::AssertionFailure() << a << ", " << b << ": other keys";
  for (const auto& [key, value] : x.items())
  {
    if (!y.contains(key)) return ::testing::AssertionFailure() << b << " lacks " << key;
    const auto& other = y[key];
    if (value.is_number() && other.is_number())
    {
      const double p = value.get<double>(), q = other.get<double>();
      if (std::abs(p - q) > relative * std::max({std::abs(p), std::abs(q), 1e-300}))
        return ::testing::AssertionFailure() << key << ": " << p << " against " << q;
    }
    else if (value != other)
      return ::testing::AssertionFailure() << key << ": " << value << " against " << other;
  }
  return ::testing::AssertionSuccess();
}

std::size_t countOf(const std::string& text, const std::string& word)
{
  std::size_t n = 0;
  for (auto at = text.find(word); at != std::string::npos; at = text.find(word, at + 1)) ++n;
  return n;
}

std::string logsOf(const std::string& folder, int count)
{
  std::string list;
  for (int i = 1; i <= count; ++i) list += " " + folder + "/t" + std::to_string(i) + ".rawlog";
  return list;
}

/// The job folders (log/config) under a batch folder.
std::vector<fs::path> jobFolders(const fs::path& out)
{
  std::vector<fs::path> folders;
  if (!fs::is_directory(out)) return folders;
  for (const auto& log : fs::directory_iterator(out))
    if (log.is_directory() && log.path().filename() != "configs")
      for (const auto& job : fs::directory_iterator(log.path()))
        if (job.is_directory()) folders.push_back(job.path());
  std::sort(folders.begin(), folders.end());
  return folders;
}
}  // namespace

TEST(BatchCommand, RunsAggregatesResumesAndMatchesOneJobAtATime)
{
  const auto logs = tinyLogs(6);
  const auto out = freshFolder("batch_basic");
  const auto two = runSonarslam("batch " + logs + " --out " + out + "/two --jobs 2");
  ASSERT_EQ(two.exitCode, 0) << two.output;
  EXPECT_NE(two.output.find("6 jobs: 6 ok, 0 failed, 0 skipped"), std::string::npos) << two.output;
  const auto csv = readFile(out + "/two/batch.csv");
  EXPECT_EQ(countOf(csv, "\n"), 7u) << csv;  // header + one row per log
  EXPECT_EQ(countOf(csv, ",ok,,60,"), 6u) << csv;  // every job ok, 60 steps, no error
  EXPECT_EQ(countOf(csv, ",,"), 6u) << "only the empty error cells are empty (truth exists)\n" << csv;
  for (const char* file : {"batch.json", "batch.md", "batch.html", "batch_ate_per_log.png",
                           "batch_ekf_vs_smoother.png"})
    EXPECT_TRUE(fs::exists(out + "/two/" + file)) << file;
  const auto jobs = jobFolders(out + "/two");
  ASSERT_EQ(jobs.size(), 6u);
  EXPECT_TRUE(fs::exists(jobs[0] / "report.html"));
  EXPECT_TRUE(fs::exists(fs::path(out) / "two/configs" / (jobs[0].filename().string() + ".ini")));

  // Again: every job complete, none runs, the same aggregate.
  const auto again = runSonarslam("batch " + logs + " --out " + out + "/two --jobs 2");
  ASSERT_EQ(again.exitCode, 0) << again.output;
  EXPECT_NE(again.output.find("6 jobs: 0 ok, 0 failed, 6 skipped"), std::string::npos);
  EXPECT_EQ(withoutTiming(readFile(out + "/two/batch.csv"), true), withoutTiming(csv));

  // Two jobs at a time in one process give the files one job at a time gives: the detections,
  // the EKF, its map and associations and the smoothed trajectories byte for byte. The smoothed
  // landmarks' covariances (Ceres's sparse-QR covariance) differ in their last bits between
  // runs whose heap layouts differ (a job on another thread, sequentially too), so they are
  // compared to 1e-9 of their size.
  const auto one = runSonarslam("batch " + logs + " --out " + out + "/one --jobs 1");
  ASSERT_EQ(one.exitCode, 0) << one.output;
  EXPECT_EQ(withoutTiming(readFile(out + "/one/batch.csv")), withoutTiming(csv));
  for (const auto& job : jobs)
  {
    const auto alone = fs::path(out) / "one" / job.parent_path().filename() / job.filename();
    for (const char* file : {"features.csv", "ekf.tum", "ekf_covariance.csv", "map.json",
                             "associations.csv", "innovations.csv", "smoother.tum",
                             "smoother_oracle.tum"})
      EXPECT_EQ(readFile(job / file), readFile(alone / file)) << job << " " << file;
    for (const char* file : {"smoothed_map.json", "smoothed_map_oracle.json"})
      EXPECT_TRUE(sameJsonNumbers(job / file, alone / file, 1e-9)) << job << " " << file;
  }
}

TEST(BatchCommand, KilledHalfWayAndStartedAgainEndsWithTheUninterruptedAggregate)
{
  const auto logs = tinyLogs(6);
  const auto out = freshFolder("batch_sigkill");
  const auto whole = runSonarslam("batch " + logs + " --out " + out + "/whole --jobs 1");
  ASSERT_EQ(whole.exitCode, 0) << whole.output;
  // One job at a time; SIGKILL as soon as two jobs have their completion records.
  const std::string killed = out + "/killed";
  const auto kill = runShell(
      std::string(SONARSLAM_BINARY_DIR) + "/bin/sonarslam batch " + logs + " --out " + killed +
      " --jobs 1 >/dev/null 2>&1 & pid=$!; for i in $(seq 2000); do "
      "[ $(ls " + killed + "/*/*/batch_job.json 2>/dev/null | wc -l) -ge 2 ] && break; "
      "sleep 0.01; done; kill -9 $pid; wait $pid; echo status=$?");
  EXPECT_NE(kill.output.find("status=137"), std::string::npos) << kill.output;  // 128 + SIGKILL
  std::size_t complete = 0;
  for (const auto& job : jobFolders(killed)) complete += fs::exists(job / "batch_job.json");
  ASSERT_GE(complete, 2u);
  ASSERT_LT(complete, 6u) << "the batch ended before it was killed";
  EXPECT_FALSE(fs::exists(killed + "/batch.csv"));  // no aggregate of a batch that did not end
  const auto resumed = runSonarslam("batch " + logs + " --out " + killed + " --jobs 1");
  ASSERT_EQ(resumed.exitCode, 0) << resumed.output;
  // The complete jobs are skipped, every other one (a folder left half-way included) runs.
  EXPECT_NE(resumed.output.find(std::to_string(6 - complete) + " ok, 0 failed, " +
                                std::to_string(complete) + " skipped"),
            std::string::npos)
      << resumed.output;
  EXPECT_EQ(withoutTiming(readFile(killed + "/batch.csv"), true),
            withoutTiming(readFile(out + "/whole/batch.csv")));
}

TEST(BatchCommand, ThreeShardsThroughGnuParallelMergeToTheSingleBatch)
{
  ASSERT_EQ(runShell("parallel --version").exitCode, 0)
      << "GNU parallel is missing: tools/install_deps.sh installs it";
  const auto logs = tinyLogs(6);
  const auto out = freshFolder("batch_shards");
  const auto single = runSonarslam("batch " + logs + " --out " + out + "/single --jobs 2");
  ASSERT_EQ(single.exitCode, 0) << single.output;
  const auto shards = runShell("parallel -j 3 " + std::string(SONARSLAM_BINARY_DIR) +
                               "/bin/sonarslam batch " + logs + " --out " + out +
                               "/shard{} --shard {}/3 --jobs 1 ::: 0 1 2");
  ASSERT_EQ(shards.exitCode, 0) << shards.output;
  EXPECT_FALSE(fs::exists(out + "/shard0/batch.csv"));  // a shard writes its record only
  const auto merge = runSonarslam("batch-merge " + out + "/shard0 " + out + "/shard2 " + out +
                                  "/shard1 --out " + out + "/merged");
  ASSERT_EQ(merge.exitCode, 0) << merge.output;
  EXPECT_EQ(withoutTiming(readFile(out + "/merged/batch.csv")),
            withoutTiming(readFile(out + "/single/batch.csv")));
  EXPECT_FALSE(fs::is_empty(out + "/merged/configs"));  // the INIs batch.json names
  // A shard of another job list (one log only) is refused, naming both records.
  const auto other =
      runSonarslam("batch " + logs + "/t1.rawlog --out " + out + "/other --shard 1/3");
  ASSERT_EQ(other.exitCode, 0) << other.output;
  const auto mixed = runSonarslam("batch-merge " + out + "/shard0 " + out + "/shard1 " + out +
                                  "/other --out " + out + "/mixed");
  EXPECT_EQ(mixed.exitCode, 2) << mixed.output;
  EXPECT_NE(mixed.output.find("different job lists"), std::string::npos) << mixed.output;
  EXPECT_NE(mixed.output.find("other/shard-1-of-3.json"), std::string::npos) << mixed.output;
  EXPECT_NE(mixed.output.find("shard0/shard-0-of-3.json"), std::string::npos) << mixed.output;
}

TEST(BatchCommand, SlurmArrayTasksShareOneFolderAndMerge)
{
  // What Slurm does for `sbatch --array=0-2 tools/slurm_batch.sh OUT LOGS`: three tasks with
  // their array variables (run here one after the other), then the merge of that one folder.
  const auto logs = tinyLogs(6);
  const auto out = freshFolder("batch_slurm");
  for (int task = 0; task < 3; ++task)
  {
    const auto result = runShell(
        "SLURM_ARRAY_TASK_ID=" + std::to_string(task) +
        " SLURM_ARRAY_TASK_COUNT=3 SLURM_ARRAY_TASK_MIN=0 SLURM_ARRAY_TASK_MAX=2 SONARSLAM=" +
        SONARSLAM_BINARY_DIR + "/bin/sonarslam " + sourcePath("tools/slurm_batch.sh") + " " +
        out + "/batch" + logsOf(logs, 3));
    ASSERT_EQ(result.exitCode, 0) << result.output;
  }
  const auto merge = runSonarslam("batch-merge " + out + "/batch --out " + out + "/batch");
  ASSERT_EQ(merge.exitCode, 0) << merge.output;
  const auto csv = readFile(out + "/batch/batch.csv");
  EXPECT_EQ(countOf(csv, ",ok,,60,"), 3u) << csv;  // one job per shard, each once
  const auto gap = runShell("SLURM_ARRAY_TASK_ID=1 SLURM_ARRAY_TASK_COUNT=2 SLURM_ARRAY_TASK_MIN=1 "
                            "SLURM_ARRAY_TASK_MAX=2 " + sourcePath("tools/slurm_batch.sh") + " " +
                            out + "/gap" + logsOf(logs, 1));
  EXPECT_EQ(gap.exitCode, 2) << gap.output;
  EXPECT_NE(gap.output.find("without gaps"), std::string::npos) << gap.output;
}

TEST(BatchCommand, SweepRunsEveryConfigurationOnEveryLogAndRanksThem)
{
  const auto logs = tinyLogs(6);
  const auto out = freshFolder("batch_sweep");
  const auto result = runSonarslam("batch" + logsOf(logs, 2) + " --out " + out +
                                   " --sweep tbf.theta_t_deg=10,30 --rank-by ate_rmse_m.smoother");
  ASSERT_EQ(result.exitCode, 0) << result.output;
  const auto csv = readFile(out + "/batch.csv");
  EXPECT_EQ(countOf(csv, "\n"), 5u) << csv;  // 2 logs x 2 configurations
  EXPECT_EQ(countOf(csv, "theta_t_deg=10-"), 2u) << csv;
  EXPECT_EQ(countOf(csv, "theta_t_deg=30-"), 2u) << csv;
  // Each configuration's INI holds its value, the effective one every option.
  std::size_t inis = 0;
  for (const auto& file : fs::directory_iterator(out + "/configs"))
    if (file.path().string().find(".effective.ini") == std::string::npos)
    {
      ++inis;
      const auto ini = readFile(file.path());
      EXPECT_TRUE(ini.find("theta_t_deg") != std::string::npos) << ini;
    }
  EXPECT_EQ(inis, 2u);
  const auto md = readFile(out + "/batch.md");
  EXPECT_NE(md.find("Configurations ranked by the median of ate_rmse_m.smoother"), std::string::npos);
  EXPECT_NE(md.find("tbf.theta_t_deg = 10"), std::string::npos);
  EXPECT_TRUE(fs::exists(out + "/batch_configurations.png"));
}

TEST(BatchCommand, AFailingLogIsRecordedAndDoesNotStopTheOthers)
{
  const auto logs = tinyLogs(6);
  const auto out = freshFolder("batch_failing");
  // A rawlog cut at two thirds of its objects' bytes (as a crash mid-recording leaves one), and
  // a file that is neither gzip nor MRPT.
  const auto cut = runShell("gzip -dc " + logs + "/t3.rawlog > " + out + "/whole && head -c $((" +
                            "$(stat -c %s " + out + "/whole) * 2 / 3)) " + out + "/whole | gzip > " +
                            out + "/cut.rawlog");
  ASSERT_EQ(cut.exitCode, 0) << cut.output;
  std::ofstream(out + "/junk.rawlog", std::ios::binary) << "this is not a rawlog\n";
  const auto result = runSonarslam("batch" + logsOf(logs, 2) + " " + out + "/cut.rawlog " + out +
                                   "/junk.rawlog --out " + out + "/batch --jobs 2");
  EXPECT_EQ(result.exitCode, 1) << result.output;
  EXPECT_NE(result.output.find("2 of 4 jobs failed"), std::string::npos) << result.output;
  const auto csv = readFile(out + "/batch/batch.csv");
  EXPECT_EQ(countOf(csv, ",ok,,60,"), 2u) << csv;
  std::istringstream lines(csv);
  for (std::string line; std::getline(lines, line);)
    if (line.rfind("cut,", 0) == 0 || line.rfind("junk,", 0) == 0)
    {
      EXPECT_NE(line.find(",failed,"), std::string::npos) << line;
      EXPECT_EQ(line.find(",failed,,"), std::string::npos) << "the error is recorded: " << line;
    }
}

TEST(BatchCommand, BadInputIsRefusedBeforeAnyJobStarts)
{
  const auto logs = tinyLogs(6);
  const auto out = freshFolder("batch_bad");
  std::ofstream(out + "/list.txt") << logs << "/t1.rawlog\n# a comment\nnothing_here.rawlog\n";
  // (The library tests check every other case: an empty folder, an unknown key, ...)
  const std::string target = " --out " + out + "/batch";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"batch /nonexistent/x.rawlog" + target, "/nonexistent/x.rawlog does not exist"},
      {"batch @" + out + "/list.txt" + target, "list.txt:3: 'nothing_here.rawlog' does not exist"},
      {"batch " + logs + " --sweep tbf.theta_t_deg=10,95" + target, "tbf.theta_t_deg=95"},
      {"batch " + logs + " --shard 3/3" + target, "--shard 3/3"},
      {"batch " + logs + " --rank-by ate" + target, "--rank-by ate"},
  };
  for (const auto& [arguments, expected] : cases)
  {
    const auto result = runSonarslam(arguments);
    EXPECT_EQ(result.exitCode, 2) << arguments << "\n" << result.output;
    EXPECT_NE(result.output.find("sonarslam: batch: "), std::string::npos) << result.output;
    EXPECT_NE(result.output.find(expected), std::string::npos) << arguments << "\n" << result.output;
    EXPECT_TRUE(jobFolders(out + "/batch").empty()) << arguments << ": a job started";
  }
}
