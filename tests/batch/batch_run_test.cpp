// The worker pool with stand-in runners: completion records, skipping, resuming after a job
// left half-way, failures that do not stop the others, and threads.

#include "test_folder.h"

#include <sonarslam/batch/batch_run.h>

#include <atomic>
#include <set>
#include <thread>

using namespace sonarslam::batch;
using namespace sonarslam::batch::testing;
namespace fs = std::filesystem;

namespace
{
/// n logs of different contents under dir/logs, one configuration "cfg".
std::vector<Job> jobsOver(const fs::path& dir, int n)
{
  std::vector<LogInput> logs;
  for (int i = 0; i < n; ++i)
  {
    const auto path = dir / "logs" / ("log" + std::to_string(i) + ".rawlog");
    writeFile(path, std::string(10 + i, 'x'));
    logs.push_back({path.string(), "log" + std::to_string(i), fs::file_size(path)});
  }
  Configuration config;
  config.id = "cfg";
  return makeJobList(logs, {config}, {(dir / "cfg.ini").string()});
}

/// A runner that writes result.txt (the log's path) and counts its calls; it throws for a log
/// whose name is in `failing`.
struct FakeRunner
{
  std::set<std::string> failing;
  std::atomic<int> calls{0};

  JobReport operator()(const JobRequest& request)
  {
    ++calls;
    EXPECT_TRUE(fs::is_empty(request.outDir)) << "the runner gets an empty folder";
    if (failing.count(fs::path(request.rawlogPath).stem().string()))
      throw std::runtime_error(request.rawlogPath + ": diverged");
    writeFile(fs::path(request.outDir) / "result.txt", request.rawlogPath);
    return {42};
  }
};

std::vector<JobStatus> statuses(const std::vector<JobOutcome>& outcomes)
{
  std::vector<JobStatus> s;
  for (const auto& o : outcomes) s.push_back(o.status);
  return s;
}
}  // namespace

TEST(BatchRun, CompleteJobsAreSkippedUnlessForcedOrTheirInputChanged)
{
  const auto dir = freshTestFolder();
  const auto jobs = jobsOver(dir, 3);
  FakeRunner runner;
  BatchRunOptions options;
  options.outDir = (dir / "out").string();
  const auto run = [&] { return runJobs(jobs, options, std::ref(runner)); };
  const auto first = run();
  EXPECT_EQ(statuses(first), std::vector<JobStatus>(3, JobStatus::Ok));
  EXPECT_EQ(first[0].steps, 42u);
  EXPECT_TRUE(fs::exists(dir / "out/log0/cfg" / kCompletionRecord));
  EXPECT_EQ(runner.calls, 3);
  // Again: every job has its record, none runs; the record keeps the steps.
  const auto second = run();
  EXPECT_EQ(statuses(second), std::vector<JobStatus>(3, JobStatus::Skipped));
  EXPECT_EQ(second[2].steps, 42u);
  EXPECT_EQ(runner.calls, 3);
  // The same size, other bytes: the hash differs, that job runs again.
  writeFile(jobs[1].log.path, std::string(11, 'y'));
  const auto third = run();
  EXPECT_EQ(statuses(third),
            (std::vector<JobStatus>{JobStatus::Skipped, JobStatus::Ok, JobStatus::Skipped}));
  EXPECT_EQ(runner.calls, 4);
  options.force = true;
  EXPECT_EQ(statuses(run()), std::vector<JobStatus>(3, JobStatus::Ok));
  EXPECT_EQ(runner.calls, 7);
}

TEST(BatchRun, AFolderLeftHalfWayIsNotCompleteAndStartsOverEmpty)
{
  const auto dir = freshTestFolder();
  const auto jobs = jobsOver(dir, 2);
  // What a job killed half-way leaves: outputs, no completion record (or a stale one of
  // another configuration).
  writeFile(dir / "out/log0/cfg/ekf.tum", "half");
  writeFile(dir / "out/log1/cfg" / kCompletionRecord,
            R"({"input_size": 11, "input_hash": "0", "config_id": "other"})");
  FakeRunner runner;  // checks that the folder it gets is empty
  BatchRunOptions options;
  options.outDir = (dir / "out").string();
  const auto outcomes = runJobs(jobs, options, std::ref(runner));
  EXPECT_EQ(statuses(outcomes), std::vector<JobStatus>(2, JobStatus::Ok));
  EXPECT_FALSE(fs::exists(dir / "out/log0/cfg/ekf.tum"));
}

TEST(BatchRun, AFailingJobIsRecordedAndTheOthersRun)
{
  const auto dir = freshTestFolder();
  const auto jobs = jobsOver(dir, 4);
  FakeRunner runner;
  runner.failing = {"log1"};
  BatchRunOptions options;
  options.outDir = (dir / "out").string();
  options.workers = 2;
  std::size_t reports = 0, failedSeen = 0;
  options.onProgress = [&](const BatchProgress& p) {
    ++reports;
    failedSeen = p.failed;
    EXPECT_EQ(p.total, 4u);
  };
  const auto outcomes = runJobs(jobs, options, std::ref(runner));
  EXPECT_EQ(statuses(outcomes), (std::vector<JobStatus>{JobStatus::Ok, JobStatus::Failed,
                                                        JobStatus::Ok, JobStatus::Ok}));
  EXPECT_NE(outcomes[1].error.find("diverged"), std::string::npos);
  EXPECT_EQ(reports, 4u);
  EXPECT_EQ(failedSeen, 1u);
  // The failure is on disk, and a failed job is not complete: the next run retries it.
  EXPECT_NE(readFile(dir / "out/log1/cfg" / kFailureRecord).find("diverged"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "out/log1/cfg" / kCompletionRecord));
  runner.failing.clear();
  const auto retry = runJobs(jobs, options, std::ref(runner));
  EXPECT_EQ(retry[1].status, JobStatus::Ok);
  EXPECT_EQ(retry[0].status, JobStatus::Skipped);
}

TEST(BatchRun, WorkersRunJobsAtTheSameTime)
{
  const auto dir = freshTestFolder();
  const auto jobs = jobsOver(dir, 4);
  std::atomic<int> running{0}, most{0};
  const JobRunner runner = [&](const JobRequest&) {
    const int now = ++running;
    for (int m = most; now > m && !most.compare_exchange_weak(m, now);) {}
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    --running;
    return JobReport{1};
  };
  BatchRunOptions options;
  options.outDir = (dir / "out").string();
  options.workers = 2;
  runJobs(jobs, options, runner);
  // Two workers, jobs of 100 ms each: two run at once, never more.
  EXPECT_EQ(most, 2);
}
