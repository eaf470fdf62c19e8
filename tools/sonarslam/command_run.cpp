// sonarslam run: detect, slam, smooth and report in one go, on one rawlog.
//
// A thin shell over pipeline::run (include/sonarslam/pipeline/pipeline.h): the rawlog is read
// once, the detectors run once and the EKF's results reach the smoother and the report in
// memory; the files are those the four subcommands write one after the other.

#include "command.h"

#include <sonarslam/pipeline/pipeline.h>

namespace sonarslam::cli
{
namespace
{
const CommandRegistration registration{"run", [](CLI::App& program) {
  auto* command = program.add_subcommand(
      "run", "Detect, slam, smooth and report in one go: the whole pipeline on one rawlog");
  auto request = std::make_shared<pipeline::RunRequest>();
  command->add_option("rawlog", request->rawlogPath, "Input rawlog")->required()->check(CLI::ExistingFile);
  command->add_option("--config", request->configPath,
                      "INI configuration (default: the built-in defaults, as config/default.ini)")
      ->check(CLI::ExistingFile);
  command->add_option("--out", request->outDir, "Output folder")->required();
  command->add_flag("--allow-truncated", request->allowTruncated,
                    "Process a truncated rawlog up to its break instead of failing");
  command->add_flag("--baseline", request->mrptBaseline,
                    "Also run MRPT's stock CRangeBearingKFSLAM2D on the point features");
  command->callback([=] {
    try
    {
      pipeline::run(*request);
    }
    catch (const pipeline::InputError& e)
    {
      throw UsageError(e.what());
    }
  });
}};
}  // namespace
}  // namespace sonarslam::cli
