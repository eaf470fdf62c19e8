// The sorted job list of a batch, its identity and its shards.

#include <sonarslam/batch/job_list.h>
#include <sonarslam/core/number_text.h>

#include <algorithm>
#include <cmath>

namespace sonarslam::batch
{
Shard parseShard(const std::string& text)
{
  const auto slash = text.find('/');
  const auto bad = [&](const std::string& why) {
    return BatchInputError("--shard " + text + ": " + why);
  };
  if (slash == std::string::npos) throw bad("expected i/N (shard i of N, i from 0 to N-1)");
  const auto index = parseNumber(text.substr(0, slash));
  const auto count = parseNumber(text.substr(slash + 1));
  if (!index || !count || *index != std::floor(*index) || *count != std::floor(*count))
    throw bad("expected whole numbers i/N");
  if (*count < 1) throw bad("N must be at least 1");
  if (*index < 0 || *index >= *count)
    throw bad("i must be from 0 to " + std::to_string(static_cast<long long>(*count) - 1) +
              " (shards are numbered from 0, as Slurm array task ids)");
  return {static_cast<std::size_t>(*index), static_cast<std::size_t>(*count)};
}

std::vector<Job> makeJobList(const std::vector<LogInput>& logs,
                             const std::vector<Configuration>& configurations,
                             const std::vector<std::string>& configPaths)
{
  std::vector<std::size_t> order(configurations.size());
  for (std::size_t c = 0; c < order.size(); ++c) order[c] = c;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return configurations[a].id < configurations[b].id;
  });
  std::vector<LogInput> sortedLogs = logs;
  std::sort(sortedLogs.begin(), sortedLogs.end(),
            [](const LogInput& a, const LogInput& b) { return a.name < b.name; });
  std::vector<Job> jobs;
  for (const auto& log : sortedLogs)
    for (std::size_t c : order)
    {
      Job job;
      job.index = jobs.size();
      job.log = log;
      job.configId = configurations[c].id;
      job.configPath = configPaths.at(c);
      jobs.push_back(std::move(job));
    }
  return jobs;
}

std::string jobListIdentity(const std::vector<Job>& jobs)
{
  std::string text;
  for (const auto& job : jobs)
    text += job.log.name + "\t" + std::to_string(job.log.size) + "\t" + job.configId + "\n";
  return textHash(text);
}

std::vector<Job> jobsOfShard(const std::vector<Job>& jobs, const Shard& shard)
{
  std::vector<Job> part;
  for (const auto& job : jobs)
    if (job.index % shard.count == shard.index) part.push_back(job);
  return part;
}

}  // namespace sonarslam::batch
