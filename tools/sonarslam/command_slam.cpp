// sonarslam slam: the detectors and the EKF-SLAM over a rawlog; writes the trajectories (TUM),
// the map, the associations, the innovations, the pose covariances, the metrics and the
// effective configuration (and nees.csv, the robot pose NEES per step, when there is truth). With --baseline mrpt, MRPT's stock EKF-SLAM runs on the same point
// features beside it.

#include "command.h"
#include "config_json.h"

#include <nlohmann/json.hpp>
#include <sonarslam/core/angle.h>
#include <sonarslam/core/atomic_file.h>
#include <sonarslam/core/option_reader.h>
#include <sonarslam/detect/feature_detector.h>
#include <sonarslam/eval/consistency.h>
#include <sonarslam/eval/trajectory_metrics.h>
#include <sonarslam/eval/wall_coverage.h>
#include <sonarslam/io/rawlog_follower.h>
#include <sonarslam/io/rawlog_reader.h>
#include <sonarslam/io/tum_writer.h>
#include <sonarslam/sim/scenario.h>
#include <sonarslam/slam/mrpt_stock_baseline.h>
#include <sonarslam/slam/odometry_noise_options.h>
#include <sonarslam/slam/output_files.h>
#include <sonarslam/slam/slam_options.h>
#include <sonarslam/slam/slam_run.h>

#include <mrpt/config/CConfigFile.h>
#include <mrpt/config/CConfigFileMemory.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <fstream>
#include <iomanip>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <sstream>

namespace sonarslam::cli
{
namespace
{
struct SlamArguments
{
  std::string rawlog, config, out, baseline;
  bool allowTruncated = false;
  bool follow = false;    ///< --follow: the rawlog is still being written.
  double followIdleS = 0;  ///< --follow-idle-s: stop after this long without data (0: SIGINT only).
  std::string map;        ///< --map: start on this map.json instead of an empty map.
  bool localize = false;  ///< --localize: keep that map frozen, estimate the robot only.
};

/// The map.json of --map as the filter's landmarks (in the map's frame, which must be the
/// rawlog's odometry frame at its first step: the robot starts at its first odometry pose).
std::vector<slam::LandmarkRecord> readStartMap(const std::string& path)
{
  try
  {
    return slam::readMapJson(path);
  }
  catch (const std::runtime_error& e)
  {
    throw UsageError(std::string("slam: --map: ") + e.what());
  }
}

/// Every section the command uses, read strictly from --config (defaults without it).
struct EffectiveOptions
{
  detect::DetectorOptions detectors;
  slam::SlamOptions slam;
  slam::OdometryNoiseOptions odometryNoise;
  slam::MrptBaselineOptions mrptBaseline;

  void saveTo(mrpt::config::CConfigFileBase& target, bool withBaseline) const
  {
    detectors.saveTo(target);
    slam.saveToConfigFile(target, "slam");
    odometryNoise.saveToConfigFile(target, "odometry_noise");
    if (withBaseline) mrptBaseline.saveToConfigFile(target, "slam_mrpt_baseline");
  }
};

EffectiveOptions loadOptions(const std::string& path)
{
  EffectiveOptions options;
  if (path.empty()) return options;
  if (!std::filesystem::is_regular_file(path))
    throw UsageError("slam: config file " + path + " does not exist");
  try
  {
    mrpt::config::CConfigFile file(path);
    options.detectors = detect::DetectorOptions::fromConfig(file);
    options.slam.loadFromConfigFile(file, "slam");
    options.odometryNoise.loadFromConfigFile(file, "odometry_noise");
    options.mrptBaseline.loadFromConfigFile(file, "slam_mrpt_baseline");
  }
  catch (const ConfigError& e)
  {
    throw UsageError(std::string("slam: ") + e.what());
  }
  return options;
}

std::vector<io::StampedPose> stamped(const std::vector<Step>& steps, const std::vector<Pose2>& poses)
{
  std::vector<io::StampedPose> out;
  for (std::size_t k = 0; k < steps.size(); ++k) out.push_back({steps[k].time, poses[k]});
  return out;
}

nlohmann::json finalErrorJson(const eval::FinalPoseError& e)
{
  return {{"x_mm", e.xMm}, {"y_mm", e.yMm}, {"theta_deg", e.thetaDeg}};
}

/// The figures of one estimated trajectory against the truth.
void addTrajectoryFigures(nlohmann::json& metrics, const std::string& name,
                          const std::vector<Pose2>& estimate, const std::vector<Pose2>& truth)
{
  metrics["final_pose_error"][name] = finalErrorJson(eval::finalPoseError(estimate, truth));
  metrics["ate_rmse_m"][name] = eval::absoluteTrajectoryRmse(estimate, truth);
  const eval::RelativePoseError rpe = eval::relativePoseError(estimate, truth, 1.0);
  metrics["rpe_per_m"][name] = rpe.translationRmse;
  metrics["rpe_rot_deg_per_m"][name] = rpe.rotationRmseDeg;
}

/// Issue 8's goal, measured: which wall stretches of at least 3 m the robot drove along are
/// line landmarks (eval/wall_coverage.h has the definitions). The map's lines are moved into the
/// true world frame by anchoring the first odometry pose (where the filter starts) onto the
/// first true pose: the identity on simulated logs, whose odometry starts at the true start.
nlohmann::json wallsJson(const sim::World& world, const std::vector<Pose2>& truth, const Pose2& odometryStart,
                         const std::vector<slam::LandmarkRecord>& map)
{
  std::vector<eval::TrueFace> faces;
  for (const auto& wall : world.walls()) faces.push_back({wall.from, wall.to});
  const Pose2 toWorld = compose(truth.front(), between(odometryStart, Pose2(0, 0, 0)));
  const double c = std::cos(toWorld.phi), s = std::sin(toWorld.phi);
  const auto point = [&](const Eigen::Vector2d& p) {
    return Point2(toWorld.x + c * p.x() - s * p.y(), toWorld.y + s * p.x() + c * p.y());
  };
  std::vector<eval::MapLine> lines;
  for (const auto& l : map)
  {
    if (l.type != slam::LandmarkType::Line) continue;
    eval::MapLine line;
    line.alpha = l.params.y() + toWorld.phi;
    line.rho = l.params.x() + toWorld.x * std::cos(line.alpha) + toWorld.y * std::sin(line.alpha);
    const slam::Segment extent = l.extent.value_or(slam::Segment{});  // none: overlaps nothing
    line.extentFrom = point(extent.a);
    line.extentTo = point(extent.b);
    line.id = l.id;
    lines.push_back(line);
  }
  const eval::WallCoverage coverage = eval::wallCoverage(faces, truth, lines);
  const auto cm = [](double v) { return std::round(v * 100) / 100; };
  nlohmann::json unmapped = nlohmann::json::array();
  for (const auto& st : coverage.stretches)
    if (!st.mapped) unmapped.push_back({cm(st.from.x), cm(st.from.y), cm(st.to.x), cm(st.to.y)});
  return {{"stretches", coverage.stretches.size()},
          {"mapped", coverage.mapped},
          {"mapped_fraction", coverage.mappedFraction},
          {"length_m", cm(coverage.length)},
          {"mapped_length_m", cm(coverage.mappedLength)},
          {"unmapped", unmapped}};
}

/// Set by SIGINT while following: stop reading, then write every output.
std::atomic<bool> followStop{false};

/// --follow: the steps of the growing rawlog as they arrive, each handed to `process` at once,
/// and its pose appended to <out>/ekf_live.tum (flushed per step); returns the run as readRun
/// would have read the finished file.
template <typename Process, typename Pose>
io::Run followRun(const SlamArguments& args, Process process, Pose pose)
{
  followStop = false;
  const auto previous = std::signal(SIGINT, [](int) { followStop = true; });
  io::Run run;
  try
  {
    io::RawlogReadOptions read;
    read.allowTruncated = args.allowTruncated;
    io::FollowOptions follow;
    follow.idleSeconds = args.followIdleS;
    follow.stop = &followStop;
    io::RawlogFollower follower(args.rawlog, read, follow);
    std::filesystem::create_directories(args.out);
    std::ofstream live(args.out + "/ekf_live.tum");
    live << std::setprecision(9) << std::fixed;
    while (auto step = follower.next())
    {
      run.steps.push_back(std::move(*step));
      process(run.steps.back());
      const Pose2 p = pose();
      live << run.steps.back().time << ' ' << p.x << ' ' << p.y << " 0 0 0 " << std::sin(0.5 * p.phi)
           << ' ' << std::cos(0.5 * p.phi) << std::endl;
    }
    run.summary = follower.summary();
  }
  catch (const io::RawlogError& e)
  {
    std::signal(SIGINT, previous);
    throw UsageError(std::string("slam: ") + e.what());
  }
  std::signal(SIGINT, previous);
  return run;
}

struct RunTimes
{
  double detectMs = 0, slamMs = 0, baselineMs = 0;
};

void run(const SlamArguments& args)
{
  const EffectiveOptions options = loadOptions(args.config);
  const bool withBaseline = args.baseline == "mrpt";

  detect::FeatureDetector detector(options.detectors);
  slam::SlamRun slamRun(options.slam, options.odometryNoise.model);
  if (!args.map.empty())
  {
    try
    {
      slamRun.startFromMap(readStartMap(args.map), args.localize);
    }
    catch (const std::invalid_argument& e)
    {
      throw UsageError("slam: --map " + args.map + ": " + e.what());
    }
  }
  std::optional<slam::MrptStockBaseline> baseline;
  if (withBaseline) baseline.emplace(options.mrptBaseline, options.odometryNoise.model);
  RunTimes times;
  using Clock = std::chrono::steady_clock;
  const auto processStep = [&](const Step& step) {
    const auto t0 = Clock::now();
    const detect::StepFeatures features = detector.process(step);
    const auto t1 = Clock::now();
    slamRun.process(features);
    const auto t2 = Clock::now();
    if (baseline) baseline->process(features);
    const auto t3 = Clock::now();
    times.detectMs += std::chrono::duration<double, std::milli>(t1 - t0).count();
    times.slamMs += std::chrono::duration<double, std::milli>(t2 - t1).count();
    times.baselineMs += std::chrono::duration<double, std::milli>(t3 - t2).count();
  };
  io::Run input;
  if (args.follow)  // each step as it arrives
    detectingOn("slam", args.rawlog, [&] {
      input = followRun(args, processStep, [&] { return slamRun.trajectory().back().pose; });
    });
  else
  {
    try
    {
      io::RawlogReadOptions read;
      read.allowTruncated = args.allowTruncated;
      input = io::readRun(args.rawlog, read);
    }
    catch (const io::RawlogError& e)
    {
      throw UsageError(std::string("slam: ") + e.what());
    }
    detectingOn("slam", args.rawlog, [&] {
      for (const Step& step : input.steps) processStep(step);
    });
  }
  const std::vector<Step>& steps = input.steps;
  std::filesystem::create_directories(args.out);
  const std::string dir = args.out + "/";

  std::vector<Pose2> odometry, ekf, truth;
  for (const Step& s : steps)
  {
    odometry.push_back(s.odometry);
    if (s.truth) truth.push_back(*s.truth);
  }
  for (const auto& p : slamRun.trajectory()) ekf.push_back(p.pose);
  const bool hasTruth = !truth.empty() && truth.size() == steps.size();

  io::writeTum(dir + "odometry.tum", stamped(steps, odometry));
  io::writeTum(dir + "ekf.tum", stamped(steps, ekf));
  if (hasTruth) io::writeTum(dir + "ground_truth.tum", stamped(steps, truth));
  std::vector<Pose2> stock;
  if (baseline)
  {
    for (const auto& p : baseline->trajectory()) stock.push_back(p.pose);
    io::writeTum(dir + "mrpt_stock.tum", stamped(steps, stock));
  }
  const auto map = slamRun.map();
  slam::writeMapJson(dir + "map.json", map);
  slam::writeAssociationsCsv(dir + "associations.csv", slamRun.associations());
  slam::writeInnovationsCsv(dir + "innovations.csv", slamRun.innovations());
  slam::writePoseCovarianceCsv(dir + "ekf_covariance.csv", slamRun.trajectory());
  mrpt::config::CConfigFileMemory effective;
  options.saveTo(effective, withBaseline);
  writeTextFileAtomically(dir + "config.ini", effective.getContent());

  const auto& counts = slamRun.counts();
  nlohmann::json metrics;
  metrics["steps"] = steps.size();
  metrics["rawlog"] = args.rawlog;
  if (!args.map.empty()) metrics["start_map"] = {{"file", args.map}, {"localize", args.localize}};
  if (hasTruth)
  {
    addTrajectoryFigures(metrics, "odometry", odometry, truth);
    addTrajectoryFigures(metrics, "ekf", ekf, truth);
    std::vector<double> nees;
    for (std::size_t k = 0; k < steps.size(); ++k)
      nees.push_back(eval::poseNees(ekf[k], slamRun.trajectory()[k].covariance, truth[k]));
    const eval::NeesSummary n = eval::summariseNees(nees);
    std::ostringstream neesCsv;
    neesCsv.precision(17);
    neesCsv << "step,time,nees\n";
    for (std::size_t k = 0; k < steps.size(); ++k) neesCsv << steps[k].index << ',' << steps[k].time << ',' << nees[k] << '\n';
    writeTextFileAtomically(dir + "nees.csv", neesCsv.str());
    metrics["nees"] = {{"mean", n.mean},
                       {"lower_bound_95", n.lowerBound},
                       {"upper_bound_95", n.upperBound},
                       {"samples", n.samples},
                       {"fraction_inside_step_bounds", n.fractionInsideStepBounds},
                       {"step_lower_bound_95", n.stepLowerBound},
                       {"step_upper_bound_95", n.stepUpperBound},
                       {"dof", 3},
                       {"note", "bounds of the mean treat the run's steps as independent samples"}};
    if (baseline) addTrajectoryFigures(metrics, "mrpt_stock", stock, truth);
    if (input.summary.scenarioText)
    {
      try
      {
        const sim::Scenario scenario = sim::Scenario::fromText(*input.summary.scenarioText, args.rawlog);
        metrics["walls"] = wallsJson(scenario.world(), truth, odometry.front(), map);
      }
      catch (const sim::ScenarioError& e)
      {
        throw UsageError(std::string("slam: the rawlog's embedded scenario: ") + e.what());
      }
    }
  }
  std::vector<Eigen::Vector2d> nu, bounds;
  for (const auto& i : slamRun.innovations())
  {
    nu.push_back(i.innovation);
    bounds.push_back(i.bound2Sigma);
  }
  metrics["innovation"] = {{"within_2sigma", eval::fractionWithinBounds(nu, bounds)},
                           {"updates", slamRun.innovations().size()}};
  std::size_t points = 0, lines = 0;
  for (const auto& l : map) (l.type == slam::LandmarkType::Point ? points : lines)++;
  metrics["landmarks"] = {{"points", points}, {"lines", lines}};
  if (baseline) metrics["landmarks"]["mrpt_stock_points"] = baseline->landmarkCount();
  // The odometry's turn-scale error the filter learned (a reported turn d is taken as
  // d (1 + s)): a wrong value here explains heading drift during turns.
  metrics["turn_scale_error"] = {{"estimate", slamRun.turnScaleError()},
                                 {"sigma", slamRun.turnScaleErrorSigma()}};
  metrics["associations"] = {{"point_updates", counts.pointUpdates},
                             {"line_updates", counts.lineUpdates},
                             {"points_initialised", counts.pointsInitialised},
                             {"lines_initialised", counts.linesInitialised},
                             {"points_detected", counts.pointsOffered},
                             {"lines_detected", counts.linesOffered},
                             {"points_paired", counts.pointsPaired},
                             {"lines_paired", counts.linesPaired},
                             {"rows", slamRun.associations().size()}};
  const double n = double(std::max<std::size_t>(1, steps.size()));
  metrics["timing"] = {{"ms_per_step", times.slamMs / n}, {"detect_ms_per_step", times.detectMs / n}};
  if (baseline) metrics["timing"]["mrpt_stock_ms_per_step"] = times.baselineMs / n;
  metrics["config"] = configAsJson(effective);
  metrics["config"]["file"] = args.config;
  writeTextFileAtomically(dir + "metrics.json", metrics.dump(2) + "\n");

  std::printf("slam: %zu steps, %zu point and %zu line landmarks, %zu point and %zu line updates\n",
              steps.size(), points, lines, counts.pointUpdates, counts.lineUpdates);
  if (hasTruth)
  {
    const auto& e = metrics["final_pose_error"];
    for (const char* name : {"odometry", "ekf", "mrpt_stock"})
      if (e.contains(name))
        std::printf("final pose error %-10s x %7.1f mm  y %7.1f mm  theta %5.2f deg  ATE %.3f m\n", name,
                    e[name]["x_mm"].get<double>(), e[name]["y_mm"].get<double>(),
                    e[name]["theta_deg"].get<double>(), metrics["ate_rmse_m"][name].get<double>());
  }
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
