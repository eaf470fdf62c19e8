// Configurations and sweeps: the grid, stable ids, and validation by the stages' loaders.

#include "test_folder.h"

#include <sonarslam/batch/configurations.h>
#include <sonarslam/batch/inputs.h>
#include <sonarslam/batch/job_list.h>

#include <gtest/gtest.h>

#include <set>

using namespace sonarslam::batch;
using namespace sonarslam::batch::testing;

TEST(BatchConfigurations, SweepsMakeTheGridWithStableDistinctIds)
{
  const std::vector<SweepAxis> axes = {parseSweep("tbf.theta_t_deg=10,20"),
                                       parseSweep("slam.confirmations=2,3,4")};
  const auto grid = makeConfigurations("", axes);
  ASSERT_EQ(grid.size(), 6u);  // 2 x 3
  std::set<std::string> ids;
  for (const auto& c : grid) ids.insert(c.id);
  EXPECT_EQ(ids.size(), 6u);
  // The last axis varies fastest; the id reads as the settings and ends with a hash.
  EXPECT_EQ(grid[0].id.rfind("theta_t_deg=10+confirmations=2-", 0), 0u) << grid[0].id;
  EXPECT_EQ(grid[1].id.rfind("theta_t_deg=10+confirmations=3-", 0), 0u) << grid[1].id;
  // Deterministic: the same grid again gives the same ids.
  const auto again = makeConfigurations("", axes);
  for (std::size_t i = 0; i < grid.size(); ++i) EXPECT_EQ(grid[i].id, again[i].id);
  // The jobs read the setting; the effective INI holds it as loaded.
  EXPECT_NE(grid[5].iniText.find("theta_t_deg"), std::string::npos);
  EXPECT_NE(grid[5].effectiveIni.find("confirmations"), std::string::npos);
}

TEST(BatchConfigurations, TheIdNamesTheEffectiveOptionsNotTheirSpelling)
{
  // theta_t_deg's default is 20: setting it to 20 (or 20.0) changes no option, so the hash part
  // of the id equals that of the defaults, and 20 and 20.0 are one configuration.
  const auto defaults = makeConfigurations("", {});
  const auto same = makeConfigurations("", {parseSweep("tbf.theta_t_deg=20,20.0")});
  ASSERT_EQ(defaults.size(), 1u);
  ASSERT_EQ(same.size(), 1u);
  EXPECT_EQ(defaults[0].id.substr(defaults[0].id.size() - 8), same[0].id.substr(same[0].id.size() - 8));
  EXPECT_EQ(defaults[0].id.rfind("defaults-", 0), 0u);
  const auto other = makeConfigurations("", {parseSweep("tbf.theta_t_deg=21")});
  EXPECT_NE(other[0].id.substr(other[0].id.size() - 8), defaults[0].id.substr(defaults[0].id.size() - 8));
}

TEST(BatchConfigurations, BadSweepsAreRefusedNamingTheSweep)
{
  EXPECT_NE(errorOf([] { parseSweep("theta_t_deg=10"); }).find("SECTION.KEY"), std::string::npos);
  EXPECT_NE(errorOf([] { parseSweep("tbf.theta_t_deg=10,,20"); }).find("empty value"),
            std::string::npos);
  const auto unknownKey =
      errorOf([] { makeConfigurations("", {parseSweep("tbf.theta_t_dg=10")}); });
  EXPECT_NE(unknownKey.find("--sweep tbf.theta_t_dg=10"), std::string::npos) << unknownKey;
  EXPECT_NE(unknownKey.find("unknown key"), std::string::npos) << unknownKey;
  // theta_t_deg is an angle in [0, 90] degrees: 200 is out of range, the error names it.
  const auto range =
      errorOf([] { makeConfigurations("", {parseSweep("tbf.theta_t_deg=10,200")}); });
  EXPECT_NE(range.find("--sweep tbf.theta_t_deg=200"), std::string::npos) << range;
  EXPECT_NE(range.find("outside"), std::string::npos) << range;
  const auto section = errorOf([] { makeConfigurations("", {parseSweep("tbff.x=1")}); });
  EXPECT_NE(section.find("unknown section [tbff]"), std::string::npos) << section;
  EXPECT_NE(errorOf([] { makeConfigurations("/nonexistent.ini", {}); }).find("/nonexistent.ini"),
            std::string::npos);
}

TEST(BatchJobList, ShardsPartitionTheSortedListDeterministically)
{
  std::vector<LogInput> logs;
  for (const char* name : {"c", "a", "b", "e", "d"}) logs.push_back({name, name, 1});
  std::vector<Configuration> configs(2);
  configs[0].id = "y";
  configs[1].id = "x";
  const auto jobs = makeJobList(logs, configs, {"y.ini", "x.ini"});
  ASSERT_EQ(jobs.size(), 10u);
  EXPECT_EQ(jobs[0].folder(), "a/x");  // logs by name, configurations by id
  EXPECT_EQ(jobs[0].configPath, "x.ini");
  EXPECT_EQ(jobs[9].folder(), "e/y");
  // Three shards: every job in exactly one, sizes 4, 3, 3.
  std::multiset<std::size_t> seen;
  std::vector<std::size_t> sizes;
  for (std::size_t i = 0; i < 3; ++i)
  {
    const auto part = jobsOfShard(jobs, parseShard(std::to_string(i) + "/3"));
    sizes.push_back(part.size());
    for (const auto& job : part) seen.insert(job.index);
  }
  EXPECT_EQ(sizes, (std::vector<std::size_t>{4, 3, 3}));
  EXPECT_EQ(seen.size(), 10u);
  for (std::size_t i = 0; i < 10; ++i) EXPECT_EQ(seen.count(i), 1u);
  // The identity changes with the list: a log of another size is another list.
  auto changed = logs;
  changed[0].size = 2;
  EXPECT_NE(jobListIdentity(jobs), jobListIdentity(makeJobList(changed, configs, {"y", "x"})));
  EXPECT_EQ(jobListIdentity(jobs), jobListIdentity(makeJobList(logs, configs, {"y", "x"})));
}

TEST(BatchJobList, ShardTextIsChecked)
{
  EXPECT_EQ(parseShard("2/3").index, 2u);
  EXPECT_NE(errorOf([] { parseShard("3/3"); }).find("from 0 to 2"), std::string::npos);
  EXPECT_NE(errorOf([] { parseShard("1/0"); }).find("at least 1"), std::string::npos);
  EXPECT_NE(errorOf([] { parseShard("a/3"); }).find("whole numbers"), std::string::npos);
  EXPECT_NE(errorOf([] { parseShard("1.5/3"); }).find("whole numbers"), std::string::npos);
  EXPECT_NE(errorOf([] { parseShard("1"); }).find("i/N"), std::string::npos);
}
