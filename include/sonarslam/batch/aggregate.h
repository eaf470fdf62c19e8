#pragma once
/// The aggregate of a batch: one row per job (batch.csv, batch.json), the summary statistics and
/// the configuration ranking (batch.md, batch.html with figures), and the shard records that
/// batch-merge combines into the same aggregate.

#include <sonarslam/batch/batch_run.h>

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace sonarslam::batch
{
/// One metric column of batch.csv: its name and the decimals that match what it measures.
struct MetricColumn
{
  std::string name;  ///< e.g. "ate_rmse_m.ekf"
  int decimals;      ///< metres 4 (0.1 mm), millimetres 1, degrees 2, ratios 2, counts 0
};

/// The metric columns, in batch.csv order: ATE of odometry, EKF and smoother, final pose errors
/// (x, y in mm, theta in degrees) of each, landmark counts and the EKF/optimum ATE ratio.
const std::vector<MetricColumn>& metricColumns();

/// True when `name` is a metric column (a valid --rank-by).
bool isMetricColumn(const std::string& name);

/// One row of the aggregate: a job and its metrics (rounded to their columns' decimals; no
/// value where the log has no ground truth or the job failed).
struct JobRow
{
  std::size_t index = 0;  ///< Position in the job list.
  std::string log, configId, status, error, folder;
  std::size_t steps = 0;
  double seconds = 0;
  std::map<std::string, std::optional<double>> metrics;
};

/// The metrics of a finished job folder (from its metrics.json), rounded; every column present,
/// empty where the file has no value. Throws std::runtime_error naming the file when it is
/// missing or not JSON.
std::map<std::string, std::optional<double>> readJobMetrics(const std::string& jobFolder);

/// `value` rounded to `decimals` decimal places.
double roundTo(double value, int decimals);

/// What the aggregate is made of.
struct Aggregate
{
  std::string jobListIdentity;
  std::size_t totalJobs = 0;  ///< Jobs in the whole list (all shards).
  std::vector<std::string> configurationIds;  ///< In grid order.
  std::map<std::string, std::vector<Setting>> settings;  ///< By configuration id.
  std::vector<JobRow> rows;  ///< Sorted by job index.
  std::string rankBy = "ate_rmse_m.ekf";
  std::optional<Shard> shard;  ///< Set for a shard's record.
};

/// The rows of this run's outcomes (metrics read from the ok and skipped jobs' folders under
/// `outDir`).
std::vector<JobRow> rowsOf(const std::vector<JobOutcome>& outcomes, const std::string& outDir);

/// batch.csv: a header and one row per job; metric cells rounded, empty without a value.
std::string batchCsv(const Aggregate& aggregate);

/// batch.json (and a shard record): the job list identity, configurations, shard, rows and the
/// summary statistics.
std::string batchJson(const Aggregate& aggregate);

/// Reads a batch.json or shard record back. Throws BatchInputError naming the file.
Aggregate readBatchJson(const std::string& path);

/// One configuration's line of the ranking.
struct ConfigurationRank
{
  std::string configId;
  std::size_t logs = 0, failed = 0;           ///< Jobs of the configuration, and failed ones.
  std::optional<double> median, mean, worst;  ///< Of the rank-by metric over the ok logs.
};

/// The configurations ranked by the median of `aggregate.rankBy` over their logs (smaller is
/// better, except for landmark counts where larger is better); configurations without a value
/// come last, ties keep grid order.
std::vector<ConfigurationRank> rankConfigurations(const Aggregate& aggregate);

/// Writes batch.csv, batch.json, batch.md, batch.html and the figures into `outDir`, each file
/// atomically.
void writeAggregate(const Aggregate& aggregate, const std::string& outDir);

/// Name of shard i's record in its batch folder: "shard-<i>-of-<N>.json".
std::string shardRecordName(const Shard& shard);

/// Combines the shard records found in `folders` (every shard-*-of-*.json in each) into the
/// aggregate of the whole job list. Throws BatchInputError when a folder holds no shard record,
/// when the records come from different job lists (naming them), or when a shard is missing or
/// present twice.
Aggregate mergeShardRecords(const std::vector<std::string>& folders);

}  // namespace sonarslam::batch
