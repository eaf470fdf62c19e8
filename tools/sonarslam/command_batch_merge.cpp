// sonarslam batch-merge: the aggregate of a sharded batch (`sonarslam batch --shard i/N`), from
// the shards' folders.

#include "command.h"

#include <sonarslam/batch/aggregate.h>

#include <cstdio>

namespace sonarslam::cli
{
namespace
{
struct MergeArguments
{
  std::vector<std::string> folders;
  std::string out, rankBy;
};

void run(const MergeArguments& args)
{
  batch::Aggregate merged;
  try
  {
    if (!args.rankBy.empty() && !batch::isMetricColumn(args.rankBy))
      throw batch::BatchInputError("--rank-by " + args.rankBy + ": not a metric");
    merged = batch::mergeShardRecords(args.folders);
  }
  catch (const batch::BatchInputError& e)
  {
    throw UsageError(std::string("batch-merge: ") + e.what());
  }
  if (!args.rankBy.empty()) merged.rankBy = args.rankBy;
  batch::writeAggregate(merged, args.out);
  std::size_t failed = 0;
  for (const auto& row : merged.rows) failed += row.status == "failed";
  std::printf("%zu jobs from %zu folder(s), %zu failed; wrote %s/batch.csv, batch.md, batch.html\n",
              merged.rows.size(), args.folders.size(), failed, args.out.c_str());
}

const CommandRegistration registration{"batch-merge", [](CLI::App& program) {
  auto* command = program.add_subcommand(
      "batch-merge", "Combine the shards of a batch (run with --shard i/N) into one aggregate");
  auto args = std::make_shared<MergeArguments>();
  command->add_option("folders", args->folders,
                      "The shards' batch folders (each holds shard-i-of-N.json records)")
      ->required();
  command->add_option("--out", args->out, "Folder for batch.csv/json/md/html")->required();
  command->add_option("--rank-by", args->rankBy,
                      "Metric ranking the configurations (default: the shards' own)");
  command->callback([=] { run(*args); });
}};
}  // namespace
}  // namespace sonarslam::cli
