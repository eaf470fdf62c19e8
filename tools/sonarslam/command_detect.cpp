// sonarslam detect: the TBF point detector and the line detector over a rawlog; writes the
// features (CSV), their figures against ground truth (JSON) and optionally the point features
// as a bearing-range rawlog for MRPT's kf-slam.
//
// The work is pipeline::detectStage (include/sonarslam/pipeline/stages.h); features.csv's
// columns are documented in include/sonarslam/results/features_csv.h.

#include "command.h"

#include <sonarslam/detect/bearing_range_export.h>
#include <sonarslam/pipeline/stages.h>

#include <iostream>

namespace sonarslam::cli
{
namespace
{
struct DetectArguments
{
  std::string rawlog, config, out, scenario, exportBearingRange;
  bool allowTruncated = false;
};

void run(const DetectArguments& args)
{
  pipeline::Detection detection;
  io::Run run;
  try
  {
    const pipeline::DetectOptions options = pipeline::loadDetectOptions(args.config);
    run = pipeline::readRawlog("detect", args.rawlog, args.allowTruncated);
    detection = pipeline::detectStage(run, args.rawlog, options, args.scenario, args.out);
  }
  catch (const pipeline::InputError& e)
  {
    throw UsageError(e.what());
  }
  if (!args.exportBearingRange.empty())
    detect::writeBearingRangeRawlog(args.exportBearingRange, run.steps, detection.features);

  const nlohmann::json& json = detection.summary;
  std::cout << "detect: " << json["steps"] << " steps, point features in "
            << json["point"]["steps_with_feature"] << " (" << json["point"]["count"]
            << " features), lines in " << json["line"]["steps_with_feature"] << " ("
            << json["line"]["count"] << ")\n";
  if (json["point"].contains("precision"))
    std::cout << "  point precision " << json["point"]["precision"] << ", recall "
              << json["point"]["recall"] << ", rmse " << json["point"]["rmse_m"]
              << " m, on-wall " << json["point"]["on_wall_fraction"] << "; line precision "
              << json["line"]["precision"] << ", offset rmse " << json["line"]["offset_rmse_m"]
              << " m\n";
  std::cout << "wrote " << args.out << "/features.csv, " << args.out << "/detection.json"
            << (args.exportBearingRange.empty() ? "" : ", " + args.exportBearingRange) << "\n";
}

const CommandRegistration registration{"detect", [](CLI::App& program) {
  auto* command = program.add_subcommand(
      "detect", "Detect TBF point features and sonar-ring line features in a rawlog and score "
                "them against the simulator's ground truth when there is one");
  auto args = std::make_shared<DetectArguments>();
  command->add_option("--rawlog", args->rawlog, "Input rawlog")->required()->check(CLI::ExistingFile);
  command->add_option("--config", args->config,
                      "INI with [tbf], [wall_rejection], [line_detector], [detection_scoring] "
                      "(default: the built-in defaults, equal to config/default.ini)");
  command->add_option("--out", args->out,
                      "Output folder (features.csv, detection.json; line_errors.csv when scored "
                      "against a scenario)")
      ->required();
  command->add_option("--scenario", args->scenario,
                      "Ground-truth scenario (default: the one embedded in the rawlog)")
      ->check(CLI::ExistingFile);
  command->add_flag("--allow-truncated", args->allowTruncated,
                    "Process a truncated rawlog up to its break instead of failing");
  command->add_option("--export-bearing-range", args->exportBearingRange,
                      "Also write the point features as a CObservationBearingRange rawlog for "
                      "MRPT's kf-slam");
  command->callback([=] { run(*args); });
}};
}  // namespace
}  // namespace sonarslam::cli
