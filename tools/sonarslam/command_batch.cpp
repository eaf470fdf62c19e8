// sonarslam batch: the whole pipeline on many rawlogs (and configurations), with a pool of
// worker threads in this one process, resumable, with an aggregate report.

#include "command.h"

#include <sonarslam/batch/aggregate.h>
#include <sonarslam/batch/batch_run.h>
#include <sonarslam/core/atomic_file.h>
#include <sonarslam/pipeline/stages.h>

#include <mrpt/system/progress.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <thread>
#include <unistd.h>

namespace fs = std::filesystem;

namespace sonarslam::cli
{
namespace
{
struct BatchArguments
{
  std::vector<std::string> inputs, sweeps;
  std::string out, config, rankBy = "ate_rmse_m.ekf", shard;
  std::size_t jobs = std::max(1u, std::thread::hardware_concurrency());
  bool force = false, baseline = false;
};

std::string duration(double seconds)
{
  char text[32];
  if (seconds < 90)
    std::snprintf(text, sizeof text, "%.0f s", seconds);
  else
    std::snprintf(text, sizeof text, "%.0f min", seconds / 60);
  return text;
}

/// A progress bar on a terminal; one plain line per job otherwise (a log file, a Slurm job).
void showProgress(const batch::BatchProgress& p)
{
  const std::string left = p.secondsLeft ? duration(*p.secondsLeft) : "?";
  if (::isatty(STDERR_FILENO))
  {
    std::fprintf(stderr, "\r%s %zu/%zu done, %zu failed, %s left   ",
                 mrpt::system::progress(double(p.done) / double(p.total), 30).c_str(), p.done,
                 p.total, p.failed, left.c_str());
    if (p.done == p.total) std::fprintf(stderr, "\n");
  }
  else
  {
    const auto& o = *p.last;
    std::fprintf(stderr, "batch: [%zu/%zu] %s %s (%.1f s)%s%s; %zu failed, %s left\n", p.done,
                 p.total, o.job.folder().c_str(), batch::statusName(o.status).c_str(), o.seconds,
                 o.error.empty() ? "" : ": ", o.error.c_str(), p.failed, left.c_str());
  }
  std::fflush(stderr);
}

void run(const BatchArguments& args)
{
  // Everything the batch needs is checked before the first job starts.
  if (args.baseline)
  {
    try
    {
      pipeline::requireMrptPeer("batch");
    }
    catch (const pipeline::InputError& e)
    {
      throw UsageError(e.what());
    }
  }
  std::vector<batch::Job> jobs;
  std::vector<batch::Configuration> configurations;
  std::optional<batch::Shard> shard;
  try
  {
    if (!batch::isMetricColumn(args.rankBy))
    {
      std::string list;
      for (const auto& c : batch::metricColumns()) list += (list.empty() ? "" : ", ") + c.name;
      throw batch::BatchInputError("--rank-by " + args.rankBy + ": not a metric (one of " + list +
                                   ")");
    }
    if (args.jobs < 1) throw batch::BatchInputError("--jobs must be at least 1");
    if (!args.shard.empty()) shard = batch::parseShard(args.shard);
    const auto logs = batch::expandInputs(args.inputs);
    std::vector<batch::SweepAxis> axes;
    for (const auto& sweep : args.sweeps) axes.push_back(batch::parseSweep(sweep));
    configurations = batch::makeConfigurations(args.config, axes);
    std::vector<std::string> configPaths;
    const fs::path configs = fs::path(args.out) / "configs";
    std::error_code error;
    fs::create_directories(configs, error);
    if (error)
      throw batch::BatchInputError("--out " + args.out + ": cannot create the batch folder (" +
                                   error.message() + ")");
    for (const auto& c : configurations)
    {
      const auto path = configs / (c.id + ".ini");
      writeTextFileAtomically(path.string(), c.iniText);
      writeTextFileAtomically((configs / (c.id + ".effective.ini")).string(), c.effectiveIni);
      configPaths.push_back(fs::absolute(path).string());
    }
    jobs = batch::makeJobList(logs, configurations, configPaths);
  }
  catch (const batch::BatchInputError& e)
  {
    throw UsageError(std::string("batch: ") + e.what());
  }
  batch::Aggregate aggregate;
  aggregate.jobListIdentity = batch::jobListIdentity(jobs);
  aggregate.totalJobs = jobs.size();
  aggregate.rankBy = args.rankBy;
  aggregate.shard = shard;
  for (const auto& c : configurations)
  {
    aggregate.configurationIds.push_back(c.id);
    aggregate.settings[c.id] = c.settings;
  }
  const auto mine = shard ? batch::jobsOfShard(jobs, *shard) : jobs;

  batch::BatchRunOptions options;
  options.outDir = args.out;
  options.workers = args.jobs;
  options.force = args.force;
  options.mrptBaseline = args.baseline;
  options.onProgress = showProgress;
  if (::isatty(STDERR_FILENO) && !mine.empty())
  {
    batch::BatchProgress start;
    start.total = mine.size();
    showProgress(start);
  }
  const auto outcomes = batch::runJobs(mine, options, batch::pipelineRunner());
  aggregate.rows = batch::rowsOf(outcomes, args.out);

  std::size_t failed = 0, skipped = 0;
  for (const auto& row : aggregate.rows)
  {
    failed += row.status == "failed";
    skipped += row.status == "skipped";
  }
  std::string written;
  if (shard)
  {
    const auto record = fs::path(args.out) / batch::shardRecordName(*shard);
    writeTextFileAtomically(record.string(), batch::batchJson(aggregate));
    written = record.string() + " (combine the shards with `sonarslam batch-merge`)";
  }
  else
  {
    batch::writeAggregate(aggregate, args.out);
    written = args.out + "/batch.csv, batch.md, batch.html";
  }
  std::printf("%zu jobs: %zu ok, %zu failed, %zu skipped; wrote %s\n", aggregate.rows.size(),
              aggregate.rows.size() - failed - skipped, failed, skipped, written.c_str());
  if (failed > 0)
    throw std::runtime_error("batch: " + std::to_string(failed) + " of " +
                             std::to_string(aggregate.rows.size()) +
                             " jobs failed (their errors are in batch.csv)");
}

const CommandRegistration registration{"batch", [](CLI::App& program) {
  auto* command = program.add_subcommand(
      "batch", "The whole pipeline on many rawlogs (x configurations) with worker threads; "
               "resumable; writes batch.csv/json/md/html");
  auto args = std::make_shared<BatchArguments>();
  command->add_option("inputs", args->inputs,
                      "Rawlog files, folders (searched recursively for *.rawlog, *.rawlog.gz) or "
                      "@manifest.txt (one path per line, relative to the manifest; # comments)")
      ->required();
  command->add_option("--out", args->out, "Batch folder: <log>/<config id>/ per job, batch.*")
      ->required();
  command->add_option("--jobs,-j", args->jobs, "Jobs run at once (default: the number of cores)")
      ->capture_default_str();
  command->add_option("--config", args->config,
                      "INI configuration (default: the built-in defaults, as config/default.ini)")
      ->check(CLI::ExistingFile);
  command->add_option("--sweep", args->sweeps,
                      "SECTION.KEY=v1,v2,...: run every value (repeat for a grid) on top of "
                      "--config, e.g. --sweep tbf.theta_t_deg=10,20,30");
  command->add_option("--rank-by", args->rankBy,
                      "Metric ranking the configurations (median over the logs)")
      ->capture_default_str();
  command->add_option("--shard", args->shard,
                      "i/N: run only the i-th (from 0) of N parts of the sorted job list; "
                      "combine with `sonarslam batch-merge`");
  command->add_flag("--force", args->force, "Redo jobs that are already complete");
  command->add_flag("--baseline", args->baseline,
                    "Also run MRPT's stock CRangeBearingKFSLAM2D in every job");
  command->callback([=] { run(*args); });
}};
}  // namespace
}  // namespace sonarslam::cli
