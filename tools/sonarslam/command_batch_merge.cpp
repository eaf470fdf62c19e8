// sonarslam batch-merge: the aggregate of a sharded batch (`sonarslam batch --shard i/N`), from
// the shards' folders.

#include "command.h"

#include <sonarslam/batch/aggregate.h>

#include <sonarslam/core/atomic_file.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace sonarslam::cli
{
namespace
{
namespace fs = std::filesystem;

std::string readText(const fs::path& path)
{
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

struct MergeArguments
{
  std::vector<std::string> folders;
  std::string out, rankBy;
};

void run(const MergeArguments& args)
{
  batch::Aggregate merged;
  std::error_code error;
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
  // The configurations' INI files beside the aggregate (batch.json names them configs/<id>.ini).
  const fs::path configs = fs::path(args.out) / "configs";
  for (const auto& folder : args.folders)
    if (fs::is_directory(fs::path(folder) / "configs") &&
        !fs::equivalent(fs::path(folder) / "configs", configs.parent_path() / "configs", error))
      for (const auto& file : fs::directory_iterator(fs::path(folder) / "configs"))
      {
        fs::create_directories(configs);
        const auto target = configs / file.path().filename();
        if (!fs::exists(target)) writeTextFileAtomically(target.string(), readText(file.path()));
      }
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
