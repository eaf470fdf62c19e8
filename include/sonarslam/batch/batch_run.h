#pragma once
/// Running a batch's jobs with a pool of worker threads in one process: resumable (a job whose
/// folder holds a matching completion record is skipped), and a failing job does not stop the
/// others.

#include <sonarslam/batch/job_list.h>

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace sonarslam::batch
{
/// What a job runner is asked to do: the whole pipeline on one log, into `outDir`.
struct JobRequest
{
  std::string rawlogPath;
  std::string configPath;  ///< INI file (never empty: the batch saves every configuration).
  std::string outDir;      ///< Exists and is empty when the runner is called.
  bool mrptBaseline = false;
};

/// What a finished job reports.
struct JobReport
{
  std::size_t steps = 0;
};

/// Runs one job; throws (any std::exception) when the log cannot be processed. Called from
/// several threads at once with different requests.
using JobRunner = std::function<JobReport(const JobRequest&)>;

/// The runner `sonarslam batch` uses: pipeline::run (detect, slam, smooth, report on one
/// rawlog, results passed in memory) with quiet output; bad input throws pipeline::InputError.
JobRunner pipelineRunner();

/// How a job of this run ended.
enum class JobStatus
{
  Ok,       ///< Ran to completion in this run.
  Failed,   ///< The runner threw; `error` says why.
  Skipped,  ///< A completion record for the same input and configuration was already there.
};

/// "ok", "failed", "skipped".
std::string statusName(JobStatus status);

/// The outcome of one job.
struct JobOutcome
{
  Job job;
  JobStatus status = JobStatus::Failed;
  std::string error;
  std::size_t steps = 0;
  double seconds = 0;  ///< The job's run time (for a skipped job: the run that completed it).
};

/// Progress of a running batch, reported after every job.
struct BatchProgress
{
  std::size_t done = 0, failed = 0, skipped = 0, total = 0;
  double elapsedSeconds = 0;
  std::optional<double> secondsLeft;  ///< Estimated from the jobs that ran (not skipped).
  const JobOutcome* last = nullptr;   ///< The job that just ended.
};

struct BatchRunOptions
{
  std::string outDir;       ///< The batch folder: job folders are outDir/<log>/<config id>.
  std::size_t workers = 1;  ///< Threads running jobs at once.
  bool force = false;       ///< Redo jobs that have a matching completion record.
  bool mrptBaseline = false;
  /// Called (from one thread at a time) after every job.
  std::function<void(const BatchProgress&)> onProgress;
};

/// Name of the completion record in a job folder, written last and atomically.
inline constexpr const char* kCompletionRecord = "batch_job.json";
/// Name of the failure record in a job folder (the error of the last attempt).
inline constexpr const char* kFailureRecord = "batch_failed.json";

/// True when `folder` holds a completion record for exactly this input (size and hash) and
/// configuration; a folder without one (a job killed half-way) is never complete.
bool hasMatchingCompletionRecord(const std::string& folder, const Job& job,
                                 const std::string& inputHash, JobOutcome* recorded = nullptr);

/// Runs the jobs (in list order, `workers` at a time). A job with a matching completion record
/// is skipped unless `force`; any other job's folder is emptied, the runner called, and the
/// completion record written last (or, when the runner throws, a failure record with the error).
/// Returns one outcome per job, in the order of `jobs`.
std::vector<JobOutcome> runJobs(const std::vector<Job>& jobs, const BatchRunOptions& options,
                                const JobRunner& runner);

}  // namespace sonarslam::batch
