#pragma once
/// The job list of a batch (every log with every configuration, sorted) and its shards.

#include <sonarslam/batch/configurations.h>
#include <sonarslam/batch/inputs.h>

#include <cstddef>
#include <string>
#include <vector>

namespace sonarslam::batch
{
/// One log run with one configuration, into its own result folder.
struct Job
{
  std::size_t index = 0;  ///< Position in the sorted job list (shared by every shard).
  LogInput log;
  std::string configId;
  std::string configPath;  ///< The configuration's INI file the job reads.
  /// The job's result folder relative to the batch folder: "<log name>/<config id>".
  std::string folder() const { return log.name + "/" + configId; }
};

/// `--shard i/N`: the i-th (0-based) of N parts.
struct Shard
{
  std::size_t index = 0, count = 1;
};

/// Parses "i/N" with 0 <= i < N; throws BatchInputError naming the text otherwise
/// ("3/3": shards are numbered from 0, as Slurm's array task ids and GNU parallel's {%}-1).
Shard parseShard(const std::string& text);

/// The sorted job list: logs by name, and for each log the configurations by id.
/// `configPaths[c]` is where configuration c's INI is saved.
std::vector<Job> makeJobList(const std::vector<LogInput>& logs,
                             const std::vector<Configuration>& configurations,
                             const std::vector<std::string>& configPaths);

/// Identity of a job list: a hash of every job's log name, input size and configuration id.
/// Shards of the same batch share it; batch-merge refuses shards whose identities differ.
std::string jobListIdentity(const std::vector<Job>& jobs);

/// The jobs of shard `shard`: those whose index modulo N is i (so a shard gets every log and
/// configuration in turn, and the parts have equal sizes to within one job).
std::vector<Job> jobsOfShard(const std::vector<Job>& jobs, const Shard& shard);

}  // namespace sonarslam::batch
