// sonarslam slam: the detectors and the EKF-SLAM over a rawlog; writes the trajectories (TUM),
// the map, the associations, the innovations, the pose covariances, the metrics and the
// effective configuration (and nees.csv, the robot pose NEES per step, when there is truth).
// With --baseline mrpt, MRPT's stock EKF-SLAM runs on the same point features beside it. The
// work is pipeline::slamStage (include/sonarslam/pipeline/stages.h): the per-step rows stream
// to their files as the filter produces them. --map starts on a saved map (--localize: frozen);
// --follow reads a rawlog still being written, step by step (io::RawlogFollower).

#include "command.h"

#include <sonarslam/io/rawlog_follower.h>
#include <sonarslam/pipeline/stages.h>
#include <sonarslam/results/map_json.h>

#include <atomic>
#include <csignal>
#include <cstdio>

namespace sonarslam::cli
{
namespace
{
struct SlamArguments
{
  std::string rawlog, config, out, baseline;
  bool allowTruncated = false;
  bool follow = false;     ///< --follow: the rawlog is still being written.
  double followIdleS = 0;  ///< --follow-idle-s: stop after this long without data (0: SIGINT only).
  std::string map;         ///< --map: start on this map.json instead of an empty map.
  bool localize = false;   ///< --localize: keep that map frozen, estimate the robot only.
};

/// Set by SIGINT while following: stop reading, then write every output.
std::atomic<bool> followStop{false};

/// --follow's steps: a growing rawlog's, as io::RawlogFollower hands them out.
class FollowedRawlog : public pipeline::StepSource
{
 public:
  FollowedRawlog(const std::string& path, const io::RawlogReadOptions& read, const io::FollowOptions& follow)
      : follower_(path, read, follow)
  {
  }
  std::optional<Step> next() override { return follower_.next(); }
  const io::RawlogSummary& summary() const override { return follower_.summary(); }

 private:
  io::RawlogFollower follower_;
};

/// SIGINT sets followStop while the object lives (the previous handler comes back after).
class StopOnSigint
{
 public:
  StopOnSigint() : previous_(std::signal(SIGINT, [](int) { followStop = true; })) { followStop = false; }
  ~StopOnSigint() { std::signal(SIGINT, previous_); }
  StopOnSigint(const StopOnSigint&) = delete;
  StopOnSigint& operator=(const StopOnSigint&) = delete;

 private:
  void (*previous_)(int);
};

void run(const SlamArguments& args)
{
  pipeline::SlamOutcome outcome;
  try
  {
    const pipeline::SlamStageOptions options = pipeline::loadSlamOptions(args.config);
    pipeline::SlamStart start;
    if (!args.map.empty())
    {
      try
      {
        start.map = results::readMapJson(args.map);
      }
      catch (const std::runtime_error& e)
      {
        throw UsageError(std::string("slam: --map: ") + e.what());
      }
      start.mapFile = args.map;
      start.localize = args.localize;
    }
    if (args.follow)  // each step as it arrives
    {
      io::RawlogReadOptions read;
      read.allowTruncated = args.allowTruncated;
      io::FollowOptions follow;
      follow.idleSeconds = args.followIdleS;
      follow.stop = &followStop;
      const StopOnSigint sigint;
      std::optional<FollowedRawlog> source;
      try
      {
        source.emplace(args.rawlog, read, follow);
      }
      catch (const io::RawlogError& e)
      {
        throw UsageError(std::string("slam: ") + e.what());
      }
      start.follow = &*source;
      outcome = pipeline::slamStage(io::Run{}, args.rawlog, args.config, options, nullptr,
                                    args.baseline == "mrpt", args.out, false, start);
    }
    else
    {
      const io::Run input = pipeline::readRawlog("slam", args.rawlog, args.allowTruncated);
      outcome = pipeline::slamStage(input, args.rawlog, args.config, options, nullptr,
                                    args.baseline == "mrpt", args.out, false, start);
    }
  }
  catch (const pipeline::InputError& e)
  {
    throw UsageError(e.what());
  }
  const std::size_t steps = std::size_t(*outcome.metrics.number({"steps"}));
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
  auto* follow = command->add_flag(
      "--follow", args->follow,
      "The rawlog is still being written (rawlog-grabber): process entries as they arrive, "
      "wait at its end, append each pose to <out>/ekf_live.tum; stop on SIGINT (or "
      "--follow-idle-s), then write every output");
  command->add_option("--follow-idle-s", args->followIdleS,
                      "With --follow: stop after this many seconds without new data (default 0: "
                      "only SIGINT stops)")
      ->check(CLI::Range(0.0, 1e9))
      ->needs(follow);
  command->add_option("--baseline", args->baseline,
                      "Also run a peer on the same point features: 'mrpt' = MRPT's stock "
                      "CRangeBearingKFSLAM2D with JCBB")
      ->check(CLI::IsMember({"mrpt"}));
  auto* map = command->add_option("--map", args->map,
                                  "Start on this map.json (e.g. a former run's) instead of an "
                                  "empty map; the robot starts at the log's first odometry pose "
                                  "in the map's frame")
                  ->check(CLI::ExistingFile);
  command->add_flag("--localize", args->localize,
                    "With --map: localisation only, the map is frozen (no landmark is moved or "
                    "added) and only the robot is estimated")
      ->needs(map);
  command->callback([=] { run(*args); });
}};
}  // namespace
}  // namespace sonarslam::cli
