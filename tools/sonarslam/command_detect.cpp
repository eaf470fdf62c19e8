// sonarslam detect: the TBF point detector and the line detector over a rawlog; writes the
// features (CSV), their figures against ground truth (JSON) and optionally the point features
// as a bearing-range rawlog for MRPT's kf-slam.
//
// features.csv columns: step, time, type (point | line); points: x, y (robot frame), world_x,
// world_y (odometry frame), cov_xx, cov_xy, cov_yy (robot frame), support (agreeing
// intersections); lines: rho, alpha (robot frame), world_rho, world_alpha (odometry frame),
// cov_rho_rho, cov_rho_alpha, cov_alpha_alpha, end_a/end_b (robot frame), world_end_a/b
// (odometry frame); sensor_id: the bus id of the reading that found a point, or of a line's
// middle sonar. Columns that do not apply to a row are empty.

#include "command.h"
#include "config_json.h"

#include <nlohmann/json.hpp>
#include <sonarslam/core/angle.h>
#include <sonarslam/core/atomic_file.h>
#include <sonarslam/core/option_reader.h>
#include <sonarslam/detect/bearing_range_export.h>
#include <sonarslam/detect/feature_detector.h>
#include <sonarslam/eval/detection_scoring.h>
#include <sonarslam/io/rawlog_reader.h>
#include <sonarslam/sim/scenario.h>

#include <mrpt/config/CConfigFile.h>
#include <mrpt/config/CConfigFileMemory.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <optional>
#include <sstream>

namespace sonarslam::cli
{
namespace
{
struct DetectArguments
{
  std::string rawlog, config, out, scenario, exportBearingRange;
};

/// The options of the detectors and of the scoring, from --config (defaults without it).
struct EffectiveOptions
{
  detect::DetectorOptions detectors;
  eval::DetectionScoringOptions scoring;

  /// Every effective value as JSON: {section: {key: value}}.
  nlohmann::json asJson() const
  {
    mrpt::config::CConfigFileMemory memory;
    detectors.saveTo(memory);
    scoring.saveToConfigFile(memory, "detection_scoring");
    return configAsJson(memory);
  }
};

EffectiveOptions loadOptions(const std::string& path)
{
  EffectiveOptions options;
  if (path.empty()) return options;
  if (!std::filesystem::is_regular_file(path))
    throw UsageError("detect: config file " + path + " does not exist");
  try
  {
    mrpt::config::CConfigFile file(path);
    options.detectors = detect::DetectorOptions::fromConfig(file);
    options.scoring.loadFromConfigFile(file, "detection_scoring");
  }
  catch (const ConfigError& e)
  {
    throw UsageError(std::string("detect: ") + e.what());
  }
  return options;
}

/// The scenario whose world is the ground truth: --scenario, else the one the rawlog embeds.
std::optional<sim::Scenario> groundTruthScenario(const DetectArguments& args,
                                                 const io::RawlogSummary& summary)
{
  try
  {
    if (!args.scenario.empty()) return sim::Scenario::fromFile(args.scenario);
    if (summary.scenarioText) return sim::Scenario::fromText(*summary.scenarioText, args.rawlog);
  }
  catch (const sim::ScenarioError& e)
  {
    throw UsageError(std::string("detect: ground truth: ") + e.what());
  }
  return std::nullopt;
}

Point2 toWorld(const Pose2& pose, const Point2& local)
{
  const Pose2 p = compose(pose, Pose2(local.x, local.y, 0));
  return {p.x, p.y};
}

/// Bus id of ring sensor `index` of the step's ring (-1 when unknown).
int sensorId(const Step& step, std::size_t index)
{
  return step.scan.ring && index < step.scan.ring->size() ? step.scan.ring->sensor(index).id : -1;
}

/// One row per feature; `steps[k]` is the step of `features[k]` (detectRun's order).
std::string featuresCsv(const std::vector<detect::StepFeatures>& features,
                        const std::vector<Step>& steps)
{
  std::ostringstream csv;
  csv.precision(9);
  csv << "step,time,type,x,y,world_x,world_y,cov_xx,cov_xy,cov_yy,support,"
         "rho,alpha,world_rho,world_alpha,cov_rho_rho,cov_rho_alpha,cov_alpha_alpha,"
         "end_a_x,end_a_y,end_b_x,end_b_y,world_end_a_x,world_end_a_y,world_end_b_x,"
         "world_end_b_y,sensor_id\n";
  csv << std::fixed;
  for (std::size_t k = 0; k < features.size(); ++k)
  {
    const auto& f = features[k];
    for (const auto& p : f.points)
    {
      const Point2 w = toWorld(f.odometry, p.position);
      csv << f.step << ',' << f.time << ",point," << p.position.x << ',' << p.position.y << ','
          << w.x << ',' << w.y << ',' << p.covariance(0, 0) << ',' << p.covariance(0, 1) << ','
          << p.covariance(1, 1) << ',' << p.supportingIntersections << ",,,,,,,,,,,,,,,"
          << sensorId(steps[k], p.sensorIndex) << '\n';
    }
    for (const auto& l : f.lines)
    {
      const double worldAlpha = wrapToPi(l.alpha + f.odometry.phi);
      const double worldRho = l.rho + f.odometry.x * std::cos(worldAlpha) +
                              f.odometry.y * std::sin(worldAlpha);
      const Point2 a = toWorld(f.odometry, l.endpointA), b = toWorld(f.odometry, l.endpointB);
      csv << f.step << ',' << f.time << ",line,,,,,,,,," << l.rho << ',' << l.alpha << ','
          << worldRho << ',' << worldAlpha << ',' << l.covariance(0, 0) << ','
          << l.covariance(0, 1) << ',' << l.covariance(1, 1) << ',' << l.endpointA.x << ','
          << l.endpointA.y << ',' << l.endpointB.x << ',' << l.endpointB.y << ',' << a.x << ','
          << a.y << ',' << b.x << ',' << b.y << ',' << sensorId(steps[k], l.middleSensor) << '\n';
    }
  }
  return csv.str();
}

/// A figure, or null when it is undefined (NaN: nothing to measure).
nlohmann::json figure(double value) { return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(); }

nlohmann::json detectionJson(const std::vector<detect::StepFeatures>& features,
                             const std::optional<eval::DetectionScore>& score,
                             const EffectiveOptions& options, const std::string& truthSource)
{
  nlohmann::json json;
  json["steps"] = features.size();
  std::size_t pointSteps = 0, points = 0, lineSteps = 0, lines = 0;
  for (const auto& f : features)
  {
    pointSteps += !f.points.empty();
    points += f.points.size();
    lineSteps += !f.lines.empty();
    lines += f.lines.size();
  }
  json["point"] = {{"steps_with_feature", pointSteps}, {"count", points}};
  json["line"] = {{"steps_with_feature", lineSteps}, {"count", lines}};
  json["ground_truth"] = truthSource.empty() ? nlohmann::json() : nlohmann::json(truthSource);
  if (score)
  {
    const auto& p = score->point;
    json["point"]["correct"] = p.correct;
    json["point"]["precision"] = figure(p.precision);
    json["point"]["recall"] = figure(p.recall);
    json["point"]["rmse_m"] = figure(p.rmse);
    json["point"]["on_wall_fraction"] = figure(p.onWallFraction);
    json["point"]["nees_mean"] = figure(p.neesMean);
    json["point"]["reflectors_seen"] = p.reflectorsSeen;
    json["point"]["reflectors_detected"] = p.reflectorsDetected;
    const auto& l = score->line;
    json["line"]["correct"] = l.correct;
    json["line"]["precision"] = figure(l.precision);
    json["line"]["angle_rmse_deg"] = figure(l.angleRmseDeg);
    json["line"]["offset_rmse_m"] = figure(l.offsetRmse);
    json["line"]["offset_mean_m"] = figure(l.offsetMean);
    json["line"]["endpoint_error_m"] = figure(l.endpointError);
    json["line"]["nees_mean"] = figure(l.neesMean);
  }
  json["config"] = options.asJson();
  return json;
}

void run(const DetectArguments& args)
{
  const EffectiveOptions options = loadOptions(args.config);
  io::Run run;
  try
  {
    run = io::readRun(args.rawlog);
  }
  catch (const io::RawlogError& e)
  {
    throw UsageError(std::string("detect: ") + e.what());
  }
  const auto features = detect::detectRun(run.steps, options.detectors);

  std::optional<eval::DetectionScore> score;
  std::string truthSource;
  const bool haveTruth = !run.steps.empty() &&
                         std::all_of(run.steps.begin(), run.steps.end(),
                                     [](const Step& s) { return s.truth.has_value(); });
  if (const auto scenario = groundTruthScenario(args, run.summary))
  {
    if (!haveTruth)
      throw UsageError("detect: " + args.rawlog +
                       " has steps without a ground-truth pose, so it cannot be scored");
    score = eval::scoreDetections(features, run.steps, scenario->world(), options.scoring);
    truthSource = args.scenario.empty() ? "embedded scenario '" + scenario->name() + "'"
                                        : args.scenario;
  }

  std::filesystem::create_directories(args.out);
  writeTextFileAtomically(args.out + "/features.csv", featuresCsv(features, run.steps));
  const nlohmann::json json = detectionJson(features, score, options, truthSource);
  writeTextFileAtomically(args.out + "/detection.json", json.dump(2) + "\n");
  if (!args.exportBearingRange.empty())
    detect::writeBearingRangeRawlog(args.exportBearingRange, run.steps, features);

  std::cout << "detect: " << json["steps"] << " steps, point features in "
            << json["point"]["steps_with_feature"] << " (" << json["point"]["count"]
            << " features), lines in " << json["line"]["steps_with_feature"] << " ("
            << json["line"]["count"] << ")\n";
  if (score)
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
  command->add_option("--out", args->out, "Output folder (features.csv, detection.json)")
      ->required();
  command->add_option("--scenario", args->scenario,
                      "Ground-truth scenario (default: the one embedded in the rawlog)")
      ->check(CLI::ExistingFile);
  command->add_option("--export-bearing-range", args->exportBearingRange,
                      "Also write the point features as a CObservationBearingRange rawlog for "
                      "MRPT's kf-slam");
  command->callback([=] { run(*args); });
}};
}  // namespace
}  // namespace sonarslam::cli
