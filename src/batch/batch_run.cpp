// The worker pool of a batch: each thread takes the next job of the list, skips it when its
// folder already holds a matching completion record, and otherwise runs it into an emptied
// folder and writes the record last (atomically), so a job killed half-way is never complete.

#include <sonarslam/batch/batch_run.h>
#include <sonarslam/core/atomic_file.h>

#include <nlohmann/json.hpp>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <thread>

namespace fs = std::filesystem;

namespace sonarslam::batch
{
std::string statusName(JobStatus status)
{
  switch (status)
  {
    case JobStatus::Ok: return "ok";
    case JobStatus::Failed: return "failed";
    case JobStatus::Skipped: return "skipped";
  }
  return "failed";
}

bool hasMatchingCompletionRecord(const std::string& folder, const Job& job,
                                 const std::string& inputHash, JobOutcome* recorded)
{
  std::ifstream in(fs::path(folder) / kCompletionRecord);
  if (!in) return false;
  const auto record = nlohmann::json::parse(in, nullptr, false);
  if (record.is_discarded() || !record.is_object()) return false;
  const bool matches = record.value("input_size", std::uintmax_t(0)) == job.log.size &&
                       record.value("input_hash", std::string()) == inputHash &&
                       record.value("config_id", std::string()) == job.configId;
  if (matches && recorded)
  {
    recorded->steps = record.value("steps", std::size_t(0));
    recorded->seconds = record.value("seconds", 0.0);
  }
  return matches;
}

namespace
{
using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point start)
{
  return std::chrono::duration<double>(Clock::now() - start).count();
}

/// Runs one job to its outcome; never throws.
JobOutcome runOne(const Job& job, const BatchRunOptions& options, const JobRunner& runner)
{
  JobOutcome outcome;
  outcome.job = job;
  const fs::path folder = fs::path(options.outDir) / job.folder();
  const auto start = Clock::now();
  try
  {
    const std::string inputHash = fileHash(job.log.path);
    if (!options.force && hasMatchingCompletionRecord(folder.string(), job, inputHash, &outcome))
    {
      outcome.status = JobStatus::Skipped;
      return outcome;
    }
    // No record (a job never started, killed half-way, failed, or for another input or
    // configuration): start from an empty folder so nothing of an earlier attempt survives.
    fs::remove_all(folder);
    fs::create_directories(folder);
    try
    {
      const JobReport report =
          runner({job.log.path, job.configPath, folder.string(), options.mrptBaseline});
      outcome.steps = report.steps;
      outcome.seconds = secondsSince(start);
      const nlohmann::json record = {{"log", job.log.name},          {"input", job.log.path},
                                     {"input_size", job.log.size},   {"input_hash", inputHash},
                                     {"config_id", job.configId},    {"steps", outcome.steps},
                                     {"seconds", outcome.seconds}};
      writeTextFileAtomically((folder / kCompletionRecord).string(), record.dump(2) + "\n");
      outcome.status = JobStatus::Ok;
      return outcome;
    }
    catch (const std::exception& e)
    {
      outcome.error = e.what();
    }
    catch (...)
    {
      outcome.error = "unknown error";
    }
    outcome.seconds = secondsSince(start);
    const nlohmann::json failure = {{"log", job.log.name},       {"input", job.log.path},
                                    {"config_id", job.configId}, {"error", outcome.error}};
    writeTextFileAtomically((folder / kFailureRecord).string(), failure.dump(2) + "\n");
  }
  catch (const std::exception& e)  // the input vanished, the folder cannot be written, ...
  {
    if (outcome.error.empty()) outcome.error = e.what();
    outcome.seconds = secondsSince(start);
  }
  outcome.status = JobStatus::Failed;
  return outcome;
}
}  // namespace

std::vector<JobOutcome> runJobs(const std::vector<Job>& jobs, const BatchRunOptions& options,
                                const JobRunner& runner)
{
  std::vector<JobOutcome> outcomes(jobs.size());
  std::atomic<std::size_t> next{0};
  std::mutex progressMutex;
  BatchProgress progress;
  progress.total = jobs.size();
  std::size_t ran = 0;  // jobs that ran (not skipped): the basis of the time estimate
  const auto start = Clock::now();

  auto work = [&] {
    for (std::size_t i; (i = next++) < jobs.size();)
    {
      outcomes[i] = runOne(jobs[i], options, runner);
      std::lock_guard<std::mutex> lock(progressMutex);
      ++progress.done;
      if (outcomes[i].status == JobStatus::Failed) ++progress.failed;
      if (outcomes[i].status == JobStatus::Skipped)
        ++progress.skipped;
      else
        ++ran;
      progress.elapsedSeconds = secondsSince(start);
      progress.secondsLeft.reset();
      if (ran > 0)
        progress.secondsLeft =
            progress.elapsedSeconds / static_cast<double>(ran) * double(jobs.size() - progress.done);
      progress.last = &outcomes[i];
      if (options.onProgress) options.onProgress(progress);
    }
  };
  const std::size_t workers = std::max<std::size_t>(1, std::min(options.workers, jobs.size()));
  std::vector<std::thread> threads;
  for (std::size_t w = 0; w < workers; ++w) threads.emplace_back(work);
  for (auto& thread : threads) thread.join();
  return outcomes;
}

}  // namespace sonarslam::batch
