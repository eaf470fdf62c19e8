// The aggregate: rounding, batch.csv, the ranking, batch.json round trip, shard merges.

#include "test_folder.h"

#include <sonarslam/batch/aggregate.h>

using namespace sonarslam::batch;
using namespace sonarslam::batch::testing;
namespace fs = std::filesystem;

namespace
{
JobRow row(std::size_t index, const std::string& log, const std::string& config,
           std::optional<double> ekfAte, const std::string& status = "ok")
{
  JobRow r;
  r.index = index;
  r.log = log;
  r.configId = config;
  r.status = status;
  r.folder = log + "/" + config;
  for (const auto& c : metricColumns()) r.metrics[c.name] = std::nullopt;
  r.metrics["ate_rmse_m.ekf"] = ekfAte;
  return r;
}

Aggregate threeConfigurations()
{
  Aggregate a;
  a.jobListIdentity = "list1";
  a.configurationIds = {"C", "B", "A"};
  // A: 0.01, 0.03, 0.02 (median 0.02); B: 0.015, 0.05 and a failure (median 0.0325);
  // C: no value (its jobs failed).
  a.rows = {row(0, "l1", "A", 0.01),  row(1, "l1", "B", 0.015), row(2, "l1", "C", {}, "failed"),
            row(3, "l2", "A", 0.03),  row(4, "l2", "B", 0.05),  row(5, "l2", "C", {}, "failed"),
            row(6, "l3", "A", 0.02),  row(7, "l3", "B", {}, "failed"),
            row(8, "l3", "C", {}, "failed")};
  a.rows[2].error = "l1: truncated, at byte 10";
  a.totalJobs = a.rows.size();
  return a;
}
}  // namespace

TEST(BatchAggregate, MetricsAreRoundedToWhatTheyMean)
{
  const auto dir = freshTestFolder();
  writeFile(dir / "metrics.json", R"({
    "ate_rmse_m": {"ekf": 2.7517e-05, "smoother": 2.0e-05},
    "final_pose_error": {"ekf": {"x_mm": 0.51003, "y_mm": 12.06, "theta_deg": 0.123456}},
    "landmarks": {"points": 3, "lines": 7},
    "causal_optimum": {"ekf_over": {"smoother_causal": 1.0349}}})");
  const auto m = readJobMetrics(dir.string());
  EXPECT_EQ(*m.at("ate_rmse_m.ekf"), 0.0);             // metres to 0.1 mm
  EXPECT_EQ(*m.at("final_x_mm.ekf"), 0.5);             // millimetres to 0.1
  EXPECT_EQ(*m.at("final_theta_deg.ekf"), 0.12);       // degrees to 0.01
  EXPECT_EQ(*m.at("ekf_optimum_ratio"), 1.38);         // 2.7517 / 2.0 = 1.37585, 2 digits
  EXPECT_EQ(*m.at("landmarks.lines"), 7.0);
  EXPECT_EQ(*m.at("ekf_causal_ratio"), 1.03);          // the EKF over the causal optimum, 2 digits
  EXPECT_FALSE(m.at("ate_rmse_m.odometry").has_value());  // not in the file: no value
  // Without [smoother] causal_every_steps there is no causal optimum: no value.
  writeFile(dir / "metrics.json", R"({"ate_rmse_m": {"ekf": 0.002}})");
  EXPECT_FALSE(readJobMetrics(dir.string()).at("ekf_causal_ratio").has_value());
}

TEST(BatchAggregate, CsvHasOneRowPerJobWithEmptyCellsWithoutValue)
{
  const auto a = threeConfigurations();
  const std::string csv = batchCsv(a);
  std::istringstream lines(csv);
  std::string header, first, third;
  std::getline(lines, header);
  std::getline(lines, first);
  std::getline(lines, third);
  std::getline(lines, third);
  EXPECT_EQ(header.rfind("log,config_id,status,error,steps,seconds,ate_rmse_m.odometry,"
                         "ate_rmse_m.ekf,ate_rmse_m.smoother,",
                         0),
            0u);
  EXPECT_NE(header.find("ekf_optimum_ratio"), std::string::npos);
  EXPECT_EQ(first.rfind("l1,A,ok,,0,0.00,,0.0100,,", 0), 0u) << first;
  // An error with a comma is quoted.
  EXPECT_EQ(third.rfind("l1,C,failed,\"l1: truncated, at byte 10\",", 0), 0u) << third;
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 10);  // header + 9 jobs
}

TEST(BatchAggregate, ConfigurationsRankByTheMedianOverTheLogs)
{
  const auto ranks = rankConfigurations(threeConfigurations());
  ASSERT_EQ(ranks.size(), 3u);
  EXPECT_EQ(ranks[0].configId, "A");
  EXPECT_DOUBLE_EQ(*ranks[0].median, 0.02);
  EXPECT_DOUBLE_EQ(*ranks[0].worst, 0.03);
  EXPECT_EQ(ranks[1].configId, "B");
  EXPECT_DOUBLE_EQ(*ranks[1].median, 0.0325);  // (0.015 + 0.05) / 2
  EXPECT_EQ(ranks[1].failed, 1u);
  EXPECT_EQ(ranks[2].configId, "C");  // no value: last
  EXPECT_FALSE(ranks[2].median.has_value());
  // Landmark counts: more is better.
  auto byPoints = threeConfigurations();
  byPoints.rankBy = "landmarks.points";
  for (auto& r : byPoints.rows) r.metrics["landmarks.points"] = r.configId == "B" ? 9 : 2;
  EXPECT_EQ(rankConfigurations(byPoints)[0].configId, "B");
}

TEST(BatchAggregate, JsonReadsBackToTheSameAggregate)
{
  const auto dir = freshTestFolder();
  auto a = threeConfigurations();
  a.settings["A"] = {{"tbf", "theta_t_deg", "10"}};
  writeFile(dir / "batch.json", batchJson(a));
  const auto back = readBatchJson((dir / "batch.json").string());
  EXPECT_EQ(batchCsv(back), batchCsv(a));
  EXPECT_EQ(back.settings.at("A").front().value, "10");
  EXPECT_EQ(back.configurationIds, a.configurationIds);
}

TEST(BatchAggregate, WriteAggregateWritesEveryFileAndTheFigures)
{
  const auto dir = freshTestFolder();
  writeAggregate(threeConfigurations(), dir.string());
  for (const char* file : {"batch.csv", "batch.json", "batch.md", "batch.html",
                           "batch_configurations.png"})
    EXPECT_TRUE(fs::exists(dir / file)) << file;
  const auto md = readFile(dir / "batch.md");
  EXPECT_NE(md.find("Configurations ranked by the median of ate_rmse_m.ekf"), std::string::npos);
  EXPECT_NE(md.find("l1: truncated, at byte 10"), std::string::npos);  // the failures table
  // No smoother ATE in these rows: that figure is left out with the reason.
  EXPECT_NE(md.find("no job has both an EKF and a smoother ATE"), std::string::npos);
}

TEST(BatchAggregate, ShardsMergeIntoTheWholeListAndOthersAreRefused)
{
  const auto dir = freshTestFolder();
  const auto whole = threeConfigurations();
  for (std::size_t i = 0; i < 2; ++i)
  {
    Aggregate part = whole;
    part.shard = Shard{i, 2};
    part.rows.clear();
    for (const auto& r : whole.rows)
      if (r.index % 2 == i) part.rows.push_back(r);
    writeFile(dir / ("s" + std::to_string(i)) / shardRecordName(*part.shard), batchJson(part));
  }
  const auto merged = mergeShardRecords({(dir / "s1").string(), (dir / "s0").string()});
  EXPECT_EQ(batchCsv(merged), batchCsv(whole));
  EXPECT_NE(errorOf([&] { mergeShardRecords({(dir / "s0").string()}); })
                .find("shard(s) 1 of 2 missing"),
            std::string::npos);
  // A shard of another job list: the error names both records.
  Aggregate other = whole;
  other.jobListIdentity = "list2";
  other.shard = Shard{1, 2};
  writeFile(dir / "t1" / shardRecordName(*other.shard), batchJson(other));
  const auto error =
      errorOf([&] { mergeShardRecords({(dir / "s0").string(), (dir / "t1").string()}); });
  EXPECT_NE(error.find("different job lists"), std::string::npos) << error;
  EXPECT_NE(error.find("s0/shard-0-of-2.json"), std::string::npos) << error;
  EXPECT_NE(error.find("t1/shard-1-of-2.json"), std::string::npos) << error;
  EXPECT_NE(errorOf([&] { mergeShardRecords({dir.string()}); }).find("holds no shard record"),
            std::string::npos);
}
