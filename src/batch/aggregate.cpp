// The aggregate of a batch: rows read from the job folders, batch.csv and batch.json, the
// ranking of the configurations, and merging shard records.

#include "batch_document.h"

#include <sonarslam/batch/aggregate.h>
#include <sonarslam/core/atomic_file.h>
#include <sonarslam/results/metrics.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>

namespace fs = std::filesystem;

namespace sonarslam::batch
{
const std::vector<MetricColumn>& metricColumns()
{
  static const std::vector<MetricColumn> columns = [] {
    std::vector<MetricColumn> c;
    for (const char* estimate : {"odometry", "ekf", "smoother"})
      c.push_back({std::string("ate_rmse_m.") + estimate, 4});  // 0.1 mm
    for (const char* estimate : {"odometry", "ekf", "smoother"})
    {
      c.push_back({std::string("final_x_mm.") + estimate, 1});
      c.push_back({std::string("final_y_mm.") + estimate, 1});
      c.push_back({std::string("final_theta_deg.") + estimate, 2});
    }
    c.push_back({"landmarks.points", 0});
    c.push_back({"landmarks.lines", 0});
    c.push_back({"ekf_optimum_ratio", 2});  // ATE of the EKF over the smoother's
    // Over the causal optimum's ([smoother] causal_every_steps), on its sampled steps.
    c.push_back({"ekf_causal_ratio", 2});
    return c;
  }();
  return columns;
}

bool isMetricColumn(const std::string& name)
{
  const auto& columns = metricColumns();
  return std::any_of(columns.begin(), columns.end(),
                     [&](const MetricColumn& c) { return c.name == name; });
}

double roundTo(double value, int decimals)
{
  const double scale = std::pow(10.0, decimals);
  const double rounded = std::round(value * scale) / scale;
  return rounded == 0 ? 0.0 : rounded;  // no "-0.0"
}

namespace
{
int decimalsOf(const std::string& column)
{
  for (const auto& c : metricColumns())
    if (c.name == column) return c.decimals;
  return 6;
}

std::string fixed(double value, int decimals)
{
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", decimals, roundTo(value, decimals));
  return text;
}

std::string csvField(const std::string& text)
{
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

nlohmann::json optionalJson(const std::optional<double>& value)
{
  return value ? nlohmann::json(*value) : nlohmann::json(nullptr);
}

/// Whether larger values of `column` are better (landmark counts); smaller otherwise.
bool largerIsBetter(const std::string& column) { return column.rfind("landmarks.", 0) == 0; }

std::vector<double> valuesOf(const std::vector<JobRow>& rows, const std::string& column,
                             const std::string& configId = "")
{
  std::vector<double> values;
  for (const auto& row : rows)
  {
    if (!configId.empty() && row.configId != configId) continue;
    if (row.status == "failed") continue;
    const auto it = row.metrics.find(column);
    if (it != row.metrics.end() && it->second) values.push_back(*it->second);
  }
  return values;
}
}  // namespace

std::optional<double> median(std::vector<double> values)
{
  if (values.empty()) return std::nullopt;
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

std::string formatMetric(const std::optional<double>& value, const std::string& column)
{
  return value ? fixed(*value, decimalsOf(column)) : std::string();
}

std::vector<MetricSummary> summarise(const std::vector<JobRow>& rows)
{
  std::vector<MetricSummary> summaries;
  for (const auto& column : metricColumns())
  {
    MetricSummary s;
    s.column = column.name;
    const auto values = valuesOf(rows, column.name);
    s.count = values.size();
    if (!values.empty())
    {
      s.median = roundTo(*median(values), column.decimals);
      double sum = 0;
      for (double v : values) sum += v;
      s.mean = roundTo(sum / values.size(), column.decimals);
      s.min = *std::min_element(values.begin(), values.end());
      s.max = *std::max_element(values.begin(), values.end());
    }
    summaries.push_back(s);
  }
  return summaries;
}

std::map<std::string, std::optional<double>> readJobMetrics(const std::string& jobFolder)
{
  const results::Metrics metrics =
      results::readMetricsJson((fs::path(jobFolder) / "metrics.json").string());
  std::map<std::string, std::optional<double>> values;
  for (const char* e : {"odometry", "ekf", "smoother"})
  {
    const std::string estimate = e;
    values["ate_rmse_m." + estimate] = metrics.number({"ate_rmse_m", e});
    values["final_x_mm." + estimate] = metrics.number({"final_pose_error", e, "x_mm"});
    values["final_y_mm." + estimate] = metrics.number({"final_pose_error", e, "y_mm"});
    values["final_theta_deg." + estimate] = metrics.number({"final_pose_error", e, "theta_deg"});
  }
  values["landmarks.points"] = metrics.number({"landmarks", "points"});
  values["landmarks.lines"] = metrics.number({"landmarks", "lines"});
  const auto ekf = values["ate_rmse_m.ekf"], smoother = values["ate_rmse_m.smoother"];
  values["ekf_optimum_ratio"] =
      ekf && smoother && *smoother > 0 ? std::optional<double>(*ekf / *smoother) : std::nullopt;
  values["ekf_causal_ratio"] = metrics.number({"causal_optimum", "ekf_over", "smoother_causal"});
  for (auto& [column, value] : values)
    if (value) value = roundTo(*value, decimalsOf(column));
  return values;
}

std::vector<JobRow> rowsOf(const std::vector<JobOutcome>& outcomes, const std::string& outDir)
{
  std::vector<JobRow> rows;
  for (const auto& outcome : outcomes)
  {
    JobRow row;
    row.index = outcome.job.index;
    row.log = outcome.job.log.name;
    row.configId = outcome.job.configId;
    row.status = statusName(outcome.status);
    row.error = outcome.error;
    row.folder = outcome.job.folder();
    row.steps = outcome.steps;
    row.seconds = roundTo(outcome.seconds, 2);
    for (const auto& column : metricColumns()) row.metrics[column.name] = std::nullopt;
    if (outcome.status != JobStatus::Failed)
    {
      try
      {
        row.metrics = readJobMetrics((fs::path(outDir) / row.folder).string());
      }
      catch (const std::exception& e)
      {
        row.status = "failed";
        row.error = e.what();
      }
    }
    rows.push_back(std::move(row));
  }
  std::sort(rows.begin(), rows.end(),
            [](const JobRow& a, const JobRow& b) { return a.index < b.index; });
  return rows;
}

std::string batchCsv(const Aggregate& aggregate)
{
  std::string csv = "log,config_id,status,error,steps,seconds";
  for (const auto& column : metricColumns()) csv += "," + column.name;
  csv += "\n";
  for (const auto& row : aggregate.rows)
  {
    csv += csvField(row.log) + "," + csvField(row.configId) + "," + row.status + "," +
           csvField(row.error) + "," + std::to_string(row.steps) + "," + fixed(row.seconds, 2);
    for (const auto& column : metricColumns())
      csv += "," + formatMetric(row.metrics.at(column.name), column.name);
    csv += "\n";
  }
  return csv;
}

std::vector<ConfigurationRank> rankConfigurations(const Aggregate& aggregate)
{
  std::vector<ConfigurationRank> ranks;
  const int decimals = decimalsOf(aggregate.rankBy);
  for (const auto& id : aggregate.configurationIds)
  {
    ConfigurationRank rank;
    rank.configId = id;
    for (const auto& row : aggregate.rows)
      if (row.configId == id)
      {
        ++rank.logs;
        if (row.status == "failed") ++rank.failed;
      }
    const auto values = valuesOf(aggregate.rows, aggregate.rankBy, id);
    if (!values.empty())
    {
      rank.median = roundTo(*median(values), decimals);
      double sum = 0;
      for (double v : values) sum += v;
      rank.mean = roundTo(sum / values.size(), decimals);
      rank.worst = largerIsBetter(aggregate.rankBy)
                       ? *std::min_element(values.begin(), values.end())
                       : *std::max_element(values.begin(), values.end());
    }
    ranks.push_back(rank);
  }
  const bool larger = largerIsBetter(aggregate.rankBy);
  std::stable_sort(ranks.begin(), ranks.end(),
                   [&](const ConfigurationRank& a, const ConfigurationRank& b) {
                     if (!a.median || !b.median) return a.median.has_value() && !b.median;
                     return larger ? *a.median > *b.median : *a.median < *b.median;
                   });
  return ranks;
}

std::string batchJson(const Aggregate& aggregate)
{
  nlohmann::json json;
  json["format"] = "sonarslam-batch-1";
  json["job_list"] = {{"identity", aggregate.jobListIdentity}, {"jobs", aggregate.totalJobs}};
  if (aggregate.shard)
    json["shard"] = {{"index", aggregate.shard->index}, {"count", aggregate.shard->count}};
  json["rank_by"] = aggregate.rankBy;
  json["configurations"] = nlohmann::json::array();
  for (const auto& id : aggregate.configurationIds)
  {
    nlohmann::json settings = nlohmann::json::object();
    if (aggregate.settings.count(id))
      for (const auto& s : aggregate.settings.at(id)) settings[s.section + "." + s.key] = s.value;
    json["configurations"].push_back(
        {{"id", id}, {"settings", settings}, {"ini", "configs/" + id + ".ini"}});
  }
  json["rows"] = nlohmann::json::array();
  std::size_t ok = 0, failed = 0, skipped = 0;
  for (const auto& row : aggregate.rows)
  {
    nlohmann::json metrics = nlohmann::json::object();
    for (const auto& column : metricColumns())
      metrics[column.name] = optionalJson(row.metrics.at(column.name));
    json["rows"].push_back({{"index", row.index},
                            {"log", row.log},
                            {"config_id", row.configId},
                            {"status", row.status},
                            {"error", row.error},
                            {"folder", row.folder},
                            {"steps", row.steps},
                            {"seconds", row.seconds},
                            {"metrics", metrics}});
    ok += row.status == "ok";
    failed += row.status == "failed";
    skipped += row.status == "skipped";
  }
  nlohmann::json summary = {{"ok", ok}, {"failed", failed}, {"skipped", skipped}};
  for (const auto& s : summarise(aggregate.rows))
    summary["metrics"][s.column] = {{"count", s.count},
                                    {"median", optionalJson(s.median)},
                                    {"mean", optionalJson(s.mean)},
                                    {"min", optionalJson(s.min)},
                                    {"max", optionalJson(s.max)}};
  json["summary"] = summary;
  json["ranking"] = nlohmann::json::array();
  for (const auto& rank : rankConfigurations(aggregate))
    json["ranking"].push_back({{"config_id", rank.configId},
                               {"logs", rank.logs},
                               {"failed", rank.failed},
                               {"median", optionalJson(rank.median)},
                               {"mean", optionalJson(rank.mean)},
                               {"worst", optionalJson(rank.worst)}});
  return json.dump(2) + "\n";
}

Aggregate readBatchJson(const std::string& path)
{
  std::ifstream in(path);
  if (!in) throw BatchInputError(path + ": cannot be read");
  const auto json = nlohmann::json::parse(in, nullptr, false);
  if (json.is_discarded() || !json.is_object() || json.value("format", "") != "sonarslam-batch-1")
    throw BatchInputError(path + ": not a sonarslam batch record");
  Aggregate aggregate;
  try
  {
    aggregate.jobListIdentity = json.at("job_list").at("identity").get<std::string>();
    aggregate.totalJobs = json.at("job_list").at("jobs").get<std::size_t>();
    aggregate.rankBy = json.value("rank_by", aggregate.rankBy);
    if (json.contains("shard"))
      aggregate.shard = Shard{json["shard"].at("index").get<std::size_t>(),
                              json["shard"].at("count").get<std::size_t>()};
    for (const auto& c : json.at("configurations"))
    {
      const auto id = c.at("id").get<std::string>();
      aggregate.configurationIds.push_back(id);
      auto& settings = aggregate.settings[id];
      for (const auto& [name, value] : c.at("settings").items())
      {
        const auto dot = name.find('.');
        settings.push_back({name.substr(0, dot), name.substr(dot + 1), value.get<std::string>()});
      }
    }
    for (const auto& r : json.at("rows"))
    {
      JobRow row;
      row.index = r.at("index").get<std::size_t>();
      row.log = r.at("log").get<std::string>();
      row.configId = r.at("config_id").get<std::string>();
      row.status = r.at("status").get<std::string>();
      row.error = r.at("error").get<std::string>();
      row.folder = r.at("folder").get<std::string>();
      row.steps = r.at("steps").get<std::size_t>();
      row.seconds = r.at("seconds").get<double>();
      for (const auto& column : metricColumns())
      {
        const auto& value = r.at("metrics").at(column.name);
        row.metrics[column.name] =
            value.is_number() ? std::optional<double>(value.get<double>()) : std::nullopt;
      }
      aggregate.rows.push_back(std::move(row));
    }
  }
  catch (const nlohmann::json::exception& e)
  {
    throw BatchInputError(path + ": malformed batch record: " + e.what());
  }
  return aggregate;
}

void writeAggregate(const Aggregate& aggregate, const std::string& outDir)
{
  fs::create_directories(outDir);
  writeTextFileAtomically((fs::path(outDir) / "batch.csv").string(), batchCsv(aggregate));
  writeTextFileAtomically((fs::path(outDir) / "batch.json").string(), batchJson(aggregate));
  writeBatchDocument(aggregate, outDir);
}

std::string shardRecordName(const Shard& shard)
{
  return "shard-" + std::to_string(shard.index) + "-of-" + std::to_string(shard.count) + ".json";
}

Aggregate mergeShardRecords(const std::vector<std::string>& folders)
{
  if (folders.empty()) throw BatchInputError("no shard folder to merge");
  const std::regex recordName(R"(shard-(\d+)-of-(\d+)\.json)");
  std::vector<std::pair<std::string, Aggregate>> records;
  for (const auto& folder : folders)
  {
    if (!fs::is_directory(folder)) throw BatchInputError(folder + " is not a folder");
    std::vector<std::string> found;
    for (const auto& entry : fs::directory_iterator(folder))
      if (std::regex_match(entry.path().filename().string(), recordName))
        found.push_back(entry.path().string());
    if (found.empty())
      throw BatchInputError(folder + " holds no shard record (shard-I-of-N.json, written by "
                                     "`sonarslam batch --shard I/N`)");
    std::sort(found.begin(), found.end());
    for (const auto& path : found)
    {
      Aggregate record = readBatchJson(path);
      if (!record.shard) throw BatchInputError(path + ": not a shard record");
      // Folders of the jobs relative to where the shard ran.
      for (auto& row : record.rows) row.folder = (fs::path(folder) / row.folder).string();
      records.emplace_back(path, std::move(record));
    }
  }
  const auto& [firstPath, first] = records.front();
  for (const auto& [path, record] : records)
    if (record.jobListIdentity != first.jobListIdentity || record.shard->count != first.shard->count)
      throw BatchInputError("shards of different job lists: " + firstPath + " (job list " +
                            first.jobListIdentity + ", " + std::to_string(first.shard->count) +
                            " shards) and " + path + " (job list " + record.jobListIdentity +
                            ", " + std::to_string(record.shard->count) + " shards)");
  std::map<std::size_t, std::string> seen;
  for (const auto& [path, record] : records)
    if (!seen.emplace(record.shard->index, path).second)
      throw BatchInputError("shard " + std::to_string(record.shard->index) + " twice: " +
                            seen[record.shard->index] + " and " + path);
  std::string missing;
  for (std::size_t i = 0; i < first.shard->count; ++i)
    if (!seen.count(i)) missing += (missing.empty() ? "" : ", ") + std::to_string(i);
  if (!missing.empty())
    throw BatchInputError("shard(s) " + missing + " of " + std::to_string(first.shard->count) +
                          " missing (job list " + first.jobListIdentity + ")");
  Aggregate merged = first;
  merged.shard.reset();
  merged.rows.clear();
  for (const auto& [path, record] : records)
    merged.rows.insert(merged.rows.end(), record.rows.begin(), record.rows.end());
  std::sort(merged.rows.begin(), merged.rows.end(),
            [](const JobRow& a, const JobRow& b) { return a.index < b.index; });
  if (merged.rows.size() != merged.totalJobs)
    throw BatchInputError("the shards hold " + std::to_string(merged.rows.size()) + " jobs of " +
                          std::to_string(merged.totalJobs) + " (job list " +
                          merged.jobListIdentity + ")");
  return merged;
}

}  // namespace sonarslam::batch
