// sonarslam detect: the TBF point detector and the line detector over a rawlog; writes the
// features (CSV), their figures against ground truth (JSON) and optionally the point features
// as a bearing-range rawlog for MRPT's kf-slam.
//
// features.csv columns: step, time, type (point | line); points: x, y (robot frame), world_x,
// world_y (odometry frame), cov_xx, cov_xy, cov_yy (robot frame), support (agreeing
// intersections); lines: rho, alpha (robot frame), world_rho, world_alpha (odometry frame),
// cov_rho_rho, cov_rho_alpha, cov_alpha_alpha, end_a/end_b (robot frame), world_end_a/b
// (odometry frame); sensor_id: the bus id of the reading that found a point, or of a line's
// middle sonar (a motion line's one sonar); line_origin: triplet (three adjacent sonars) or
// motion (one sonar's readings while the robot moved). Columns that do not apply to a row
// are empty.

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
  bool allowTruncated = false;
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

/// The columns of features.csv. Points fill the point columns, lines the line columns; the
/// others stay empty, so every row has every column.
const std::vector<std::string> kFeatureColumns = {
    "step", "time", "type", "x", "y", "world_x", "world_y", "cov_xx", "cov_xy", "cov_yy",
    "support", "rho", "alpha", "world_rho", "world_alpha", "cov_rho_rho", "cov_rho_alpha",
    "cov_alpha_alpha", "end_a_x", "end_a_y", "end_b_x", "end_b_y", "world_end_a_x",
    "world_end_a_y", "world_end_b_x", "world_end_b_y", "sensor_id", "line_origin"};

/// One CSV row, filled by column name.
class FeatureRow
{
 public:
  FeatureRow() : fields_(kFeatureColumns.size()) {}

  template <typename Value>
  FeatureRow& set(const std::string& column, const Value& value)
  {
    const auto at = std::find(kFeatureColumns.begin(), kFeatureColumns.end(), column);
    std::ostringstream text;
    text.precision(9);
    text << std::fixed << value;
    fields_.at(static_cast<std::size_t>(at - kFeatureColumns.begin())) = text.str();
    return *this;
  }

  std::string line() const
  {
    std::string joined;
    for (std::size_t i = 0; i < fields_.size(); ++i) joined += (i ? "," : "") + fields_[i];
    return joined + "\n";
  }

 private:
  std::vector<std::string> fields_;
};

std::string pointRow(const detect::StepFeatures& f, const detect::PointFeature& p, const Step& step)
{
  const Point2 w = toWorld(f.odometry, p.position);
  return FeatureRow()
      .set("step", f.step).set("time", f.time).set("type", "point")
      .set("x", p.position.x).set("y", p.position.y).set("world_x", w.x).set("world_y", w.y)
      .set("cov_xx", p.covariance(0, 0)).set("cov_xy", p.covariance(0, 1))
      .set("cov_yy", p.covariance(1, 1)).set("support", p.supportingIntersections)
      .set("sensor_id", sensorId(step, p.sensorIndex))
      .line();
}

std::string lineRow(const detect::StepFeatures& f, const detect::LineFeature& l, const Step& step)
{
  const double worldAlpha = wrapToPi(l.alpha + f.odometry.phi);
  const double worldRho =
      l.rho + f.odometry.x * std::cos(worldAlpha) + f.odometry.y * std::sin(worldAlpha);
  const Point2 a = toWorld(f.odometry, l.endpointA), b = toWorld(f.odometry, l.endpointB);
  return FeatureRow()
      .set("step", f.step).set("time", f.time).set("type", "line")
      .set("rho", l.rho).set("alpha", l.alpha).set("world_rho", worldRho)
      .set("world_alpha", worldAlpha).set("cov_rho_rho", l.covariance(0, 0))
      .set("cov_rho_alpha", l.covariance(0, 1)).set("cov_alpha_alpha", l.covariance(1, 1))
      .set("end_a_x", l.endpointA.x).set("end_a_y", l.endpointA.y)
      .set("end_b_x", l.endpointB.x).set("end_b_y", l.endpointB.y)
      .set("world_end_a_x", a.x).set("world_end_a_y", a.y)
      .set("world_end_b_x", b.x).set("world_end_b_y", b.y)
      .set("sensor_id", sensorId(step, l.middleSensor))
      .set("line_origin", l.origin == detect::LineOrigin::Motion ? "motion" : "triplet")
      .line();
}

/// One row per feature; `steps[k]` is the step of `features[k]` (detectRun's order).
std::string featuresCsv(const std::vector<detect::StepFeatures>& features,
                        const std::vector<Step>& steps)
{
  std::string csv;
  for (std::size_t i = 0; i < kFeatureColumns.size(); ++i)
    csv += (i ? "," : "") + kFeatureColumns[i];
  csv += "\n";
  for (std::size_t k = 0; k < features.size(); ++k)
  {
    for (const auto& p : features[k].points) csv += pointRow(features[k], p, steps[k]);
    for (const auto& l : features[k].lines) csv += lineRow(features[k], l, steps[k]);
  }
  return csv;
}

/// A figure, or null when it is undefined (NaN: nothing to measure).
nlohmann::json figure(double value) { return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(); }

nlohmann::json detectionJson(const std::vector<detect::StepFeatures>& features,
                             const std::optional<eval::DetectionScore>& score,
                             const EffectiveOptions& options, const std::string& truthSource)
{
  nlohmann::json json;
  json["steps"] = features.size();
  std::size_t pointSteps = 0, points = 0, lineSteps = 0, lines = 0, motionLines = 0;
  std::size_t fresh = 0, repeated = 0;
  for (const auto& f : features)
  {
    pointSteps += !f.points.empty();
    points += f.points.size();
    lineSteps += !f.lines.empty();
    lines += f.lines.size();
    for (const auto& l : f.lines) motionLines += l.origin == detect::LineOrigin::Motion;
    fresh += f.freshReadings;
    repeated += f.repeatedReadings;
  }
  json["point"] = {{"steps_with_feature", pointSteps}, {"count", points}};
  json["line"] = {{"steps_with_feature", lineSteps}, {"count", lines}, {"motion_count", motionLines}};
  json["readings"] = {{"fresh", fresh},
                      {"repeated", repeated},
                      {"fresh_fraction", figure(double(fresh) / double(fresh + repeated))}};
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
    io::RawlogReadOptions reading;
    reading.allowTruncated = args.allowTruncated;
    run = io::readRun(args.rawlog, reading);
  }
  catch (const io::RawlogError& e)
  {
    throw UsageError(std::string("detect: ") + e.what());
  }
  const auto features = detectingOn("detect", args.rawlog,
                                    [&] { return detect::detectRun(run.steps, options.detectors); });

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
  command->add_flag("--allow-truncated", args->allowTruncated,
                    "Process a truncated rawlog up to its break instead of failing");
  command->add_option("--export-bearing-range", args->exportBearingRange,
                      "Also write the point features as a CObservationBearingRange rawlog for "
                      "MRPT's kf-slam");
  command->callback([=] { run(*args); });
}};
}  // namespace
}  // namespace sonarslam::cli
