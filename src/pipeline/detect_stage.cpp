// The detect stage: the TBF point detector and the line detector over a run's steps, scored
// against the simulator's ground truth when there is one (features.csv, detection.json).

#include "config_file.h"

#include <sonarslam/core/atomic_file.h>
#include <sonarslam/core/option_reader.h>
#include "pipeline/auto_settings.h"
#include "pipeline/config_json.h"
#include <sonarslam/pipeline/stages.h>
#include <sonarslam/results/features_csv.h>
#include <sonarslam/sim/scenario.h>

#include <mrpt/config/CConfigFile.h>
#include <mrpt/config/CConfigFileMemory.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <sstream>

namespace sonarslam::pipeline
{
namespace
{
/// The scenario whose world is the ground truth: `scenarioPath`, else the one the rawlog embeds.
std::optional<sim::Scenario> groundTruthScenario(const std::string& scenarioPath,
                                                 const std::string& rawlogPath,
                                                 const io::RawlogSummary& summary)
{
  try
  {
    if (!scenarioPath.empty()) return sim::Scenario::fromFile(scenarioPath);
    if (summary.scenarioText) return sim::Scenario::fromText(*summary.scenarioText, rawlogPath);
  }
  catch (const sim::ScenarioError& e)
  {
    throw InputError(std::string("detect: ground truth: ") + e.what());
  }
  return std::nullopt;
}

/// A figure, or null when it is undefined (NaN: nothing to measure).
nlohmann::json figure(double value) { return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(); }

nlohmann::json optionsJson(const DetectOptions& options)
{
  mrpt::config::CConfigFileMemory memory;
  options.detectors.saveTo(memory);
  options.scoring.saveToConfigFile(memory, "detection_scoring");
  return configAsJson(memory);
}

nlohmann::json detectionJson(const std::vector<detect::StepFeatures>& features,
                             const std::optional<eval::DetectionScore>& score,
                             const DetectOptions& options, const std::string& truthSource)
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
  json["config"] = optionsJson(options);
  AutoSettingsTally tally;
  for (const auto& f : features) tally.add(f);
  json["resolved"] = resolvedDetectorJson(tally, options.detectors.tbf);
  return json;
}
}  // namespace

io::Run readRawlog(const std::string& command, const std::string& path, bool allowTruncated)
{
  try
  {
    io::RawlogReadOptions reading;
    reading.allowTruncated = allowTruncated;
    return io::readRun(path, reading);
  }
  catch (const io::RawlogError& e)
  {
    throw InputError(command + ": " + e.what());
  }
}

DetectOptions loadDetectOptions(const std::string& path)
{
  DetectOptions options;
  loadConfigFile("detect", path, [&](const mrpt::config::CConfigFileBase& file) {
    options.detectors = detect::DetectorOptions::fromConfig(file);
    options.scoring.loadFromConfigFile(file, "detection_scoring");
  });
  return options;
}

namespace
{
/// Every correct line detection's error against its true face (tools/line_errors.py).
void writeLineErrorsCsv(const std::string& path, const std::vector<eval::LineErrorRecord>& errors)
{
  std::ostringstream out;
  out << std::setprecision(9)
      << "step,face,face_name,line_origin,readings,true_travel_m,error_rho,error_alpha,"
         "cov_rho_rho,cov_rho_alpha,cov_alpha_alpha\n";
  for (const auto& e : errors)
    out << e.step << ',' << e.face << ',' << e.faceName << ','
        << (e.origin == detect::LineOrigin::Motion ? "motion" : "triplet") << ',' << e.readings
        << ',' << e.travel << ',' << e.error.x() << ',' << e.error.y() << ','
        << e.covariance(0, 0) << ',' << e.covariance(0, 1) << ',' << e.covariance(1, 1) << '\n';
  writeTextFileAtomically(path, out.str());
}
}  // namespace

Detection detectStage(const io::Run& run, const std::string& rawlogPath, const DetectOptions& options,
                      const std::string& scenarioPath, const std::string& outDir)
{
  Detection detection;
  const auto start = std::chrono::steady_clock::now();
  try
  {
    detection.features = detect::detectRun(run.steps, options.detectors);
  }
  catch (const ReadingStreamError& e)
  {
    throw InputError("detect: " + rawlogPath + ": " + e.what());
  }
  catch (const ConfigError& e)
  {
    throw InputError("detect: " + rawlogPath + ": " + e.what());
  }
  detection.milliseconds =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();

  std::optional<eval::DetectionScore> score;
  std::string truthSource;
  const bool haveTruth = !run.steps.empty() &&
                         std::all_of(run.steps.begin(), run.steps.end(),
                                     [](const Step& s) { return s.truth.has_value(); });
  if (const auto scenario = groundTruthScenario(scenarioPath, rawlogPath, run.summary))
  {
    if (!haveTruth)
      throw InputError("detect: " + rawlogPath +
                       " has steps without a ground-truth pose, so it cannot be scored");
    score = eval::scoreDetections(detection.features, run.steps, scenario->world(), options.scoring);
    truthSource = scenarioPath.empty() ? "embedded scenario '" + scenario->name() + "'" : scenarioPath;
  }

  std::filesystem::create_directories(outDir);
  results::writeFeaturesCsv(outDir + "/features.csv", detection.features, run.steps);
  if (score) writeLineErrorsCsv(outDir + "/line_errors.csv", score->line.errors);
  detection.summary = detectionJson(detection.features, score, options, truthSource);
  writeTextFileAtomically(outDir + "/detection.json", detection.summary.dump(2) + "\n");
  return detection;
}

}  // namespace sonarslam::pipeline
