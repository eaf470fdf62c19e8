// sonarslam slam: the detectors and the EKF-SLAM over a rawlog; writes the trajectories (TUM),
// the map, the associations, the innovations, the pose covariances, the metrics and the
// effective configuration (and nees.csv, the robot pose NEES per step, when there is truth).
// With --baseline mrpt, MRPT's stock EKF-SLAM runs on the same point features beside it. The
// work is pipeline::slamStage (include/sonarslam/pipeline/stages.h): the per-step rows stream
// to their files as the filter produces them.

#include "command.h"

#include <sonarslam/pipeline/stages.h>

#include <cstdio>

namespace sonarslam::cli
{
namespace
{
struct SlamArguments
{
  std::string rawlog, config, out, baseline;
  bool allowTruncated = false;
};

void run(const SlamArguments& args)
{
  pipeline::SlamOutcome outcome;
  std::size_t steps = 0;
  try
  {
    const pipeline::SlamStageOptions options = pipeline::loadSlamOptions(args.config);
    const io::Run input = pipeline::readRawlog("slam", args.rawlog, args.allowTruncated);
    steps = input.steps.size();
    outcome = pipeline::slamStage(input, args.rawlog, args.config, options, nullptr,
                                  args.baseline == "mrpt", args.out, false);
  }
  catch (const pipeline::InputError& e)
  {
    throw UsageError(e.what());
  }
  const results::Metrics& metrics = outcome.metrics;
  std::printf("slam: %zu steps, %.0f point and %.0f line landmarks, %zu point and %zu line updates\n",
              steps, *metrics.number({"landmarks", "points"}), *metrics.number({"landmarks", "lines"}),
              outcome.pointUpdates, outcome.lineUpdates);
  for (const char* name : {"odometry", "ekf", "mrpt_stock"})
    if (const auto e = metrics.trajectory(name))
      std::printf("final pose error %-10s x %7.1f mm  y %7.1f mm  theta %5.2f deg  ATE %.3f m\n", name,
                  e->finalError.xMm, e->finalError.yMm, e->finalError.thetaDeg, e->ateRmse);
  std::printf("wrote %s\n", args.out.c_str());
}

const CommandRegistration registration{"slam", [](CLI::App& program) {
  auto* command = program.add_subcommand(
      "slam", "Run the point and line detectors and the EKF-SLAM (JCBB association) over a "
              "rawlog; write trajectories, map, associations, innovations and metrics");
  auto args = std::make_shared<SlamArguments>();
  command->add_option("--rawlog", args->rawlog, "Input rawlog (either MRPT format)")
      ->required()
      ->check(CLI::ExistingFile);
  command->add_option("--config", args->config,
                      "INI file with the [tbf], [wall_rejection], [line_detector], [slam], "
                      "[odometry_noise] and [slam_mrpt_baseline] sections (default: built-in "
                      "defaults, equal to config/default.ini)");
  command->add_option("--out", args->out, "Output folder")->required();
  command->add_flag("--allow-truncated", args->allowTruncated,
                    "Keep the steps before a truncated or corrupt rawlog entry instead of failing");
  command->add_option("--baseline", args->baseline,
                      "Also run a peer on the same point features: 'mrpt' = MRPT's stock "
                      "CRangeBearingKFSLAM2D with JCBB")
      ->check(CLI::IsMember({"mrpt"}));
  command->callback([=] { run(*args); });
}};
}  // namespace
}  // namespace sonarslam::cli
