// The slam stage: the EKF-SLAM (and MRPT's stock peer) over a run's features. Its per-step
// records stream to their files as the filter produces them (slam::RecordFiles).

#include "config_file.h"

#include <sonarslam/core/angle.h>
#include <sonarslam/core/atomic_file.h>
#include <sonarslam/core/option_reader.h>
#include <sonarslam/eval/consistency.h>
#include <sonarslam/eval/trajectory_metrics.h>
#include <sonarslam/eval/wall_coverage.h>
#include "pipeline/auto_settings.h"
#include "pipeline/config_json.h"
#include <sonarslam/pipeline/stages.h>
#include <sonarslam/results/map_json.h>
#include <sonarslam/results/readings_csv.h>
#include <sonarslam/slam/record_files.h>
#include <sonarslam/results/slam_csv.h>
#include <sonarslam/results/tum.h>
#include <sonarslam/sim/scenario.h>

#include <mrpt/config/CConfigFile.h>
#include <mrpt/config/CConfigFileMemory.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <set>
#include <sstream>

namespace sonarslam::pipeline
{
namespace
{
std::vector<results::StampedPose> stamped(const std::vector<Step>& steps, const std::vector<Pose2>& poses)
{
  std::vector<results::StampedPose> out;
  for (std::size_t k = 0; k < steps.size(); ++k) out.push_back({steps[k].time, poses[k]});
  return out;
}

/// Every step's true pose, when every step has one (nothing otherwise).
std::vector<Pose2> truthOf(const std::vector<Step>& steps)
{
  std::vector<Pose2> truth;
  for (const Step& s : steps)
    if (s.truth) truth.push_back(*s.truth);
  if (truth.size() != steps.size()) truth.clear();
  return truth;
}

/// Issue 8's goal, measured: which wall stretches of at least 3 m the robot drove along are
/// line landmarks (eval/wall_coverage.h has the definitions), with the map's lines moved into the
/// true world frame by `toWorld`.
/// The map's line landmarks moved into the true world frame by `toWorld`.
std::vector<eval::MapLine> mapLinesInWorld(const Pose2& toWorld, const std::vector<results::Landmark>& map)
{
  const double c = std::cos(toWorld.phi), s = std::sin(toWorld.phi);
  const auto point = [&](const Point2& p) {
    return Point2(toWorld.x + c * p.x - s * p.y, toWorld.y + s * p.x + c * p.y);
  };
  std::vector<eval::MapLine> lines;
  for (const auto& l : map)
  {
    if (l.type != results::LandmarkType::Line) continue;
    eval::MapLine line;
    line.alpha = l.params.y() + toWorld.phi;
    line.rho = l.params.x() + toWorld.x * std::cos(line.alpha) + toWorld.y * std::sin(line.alpha);
    // No extent: a zero-length segment at the origin, which overlaps nothing.
    const auto extent = l.extent.value_or(std::array<Point2, 2>{Point2(0, 0), Point2(0, 0)});
    line.extentFrom = point(extent[0]);
    line.extentTo = point(extent[1]);
    line.id = l.id;
    lines.push_back(line);
  }
  return lines;
}

eval::WallCoverage wallCoverage(const std::vector<eval::TrueFace>& faces, const std::vector<Pose2>& truth,
                                const Pose2& toWorld, const std::vector<results::Landmark>& map)
{
  return eval::wallCoverage(faces, truth, mapLinesInWorld(toWorld, map));
}

/// The line readings of readings.csv (relabelled by merges.csv) of the landmarks in `map`, each
/// transducer placed at the true pose of its step.
std::vector<eval::TrueFrameReading> lineReadingsAtTruth(const std::string& dir,
                                                        const std::vector<Pose2>& truth,
                                                        const std::vector<results::Landmark>& map)
{
  std::vector<results::ReadingUpdate> rows = results::readReadingsCsv(dir + "readings.csv");
  results::applyMerges(rows, results::readMergesCsv(dir + "merges.csv"));
  std::set<int> lines;
  for (const auto& l : map)
    if (l.type == results::LandmarkType::Line) lines.insert(l.id);
  std::vector<eval::TrueFrameReading> out;
  for (const auto& r : rows)
  {
    if (r.type != results::LandmarkType::Line || !lines.count(r.landmarkId) || r.step >= truth.size())
      continue;
    const Pose2 t = compose(truth[r.step], r.transducer);
    out.push_back({r.landmarkId, Point2(t.x, t.y), t.phi, r.range, r.sigma});
  }
  return out;
}

/// The wall coverage in two frames and by readings. `mapped` anchors the first odometry pose
/// (where the filter starts) onto the first true pose (the identity on simulated logs, whose
/// odometry starts at the true start): what a robot navigating in the map frame has, drift
/// included, so a wall mapped 0.3 m off after a 2-degree heading error does not count. `aligned`
/// moves the map by the ATE's alignment of the EKF trajectory onto the truth
/// (eval::alignPositions, evo's `--align`): the map's global placement, which no sonar
/// observation fixes, is taken out as it is for the ATE, and what is left asks whether each wall
/// became a line landmark at all. `by_readings` asks that with the truth instead of a frame: the
/// landmark whose own readings, placed at the true poses, are the stretch's echoes
/// (eval::wallCoverageByReadings; `sonarslam slam` with config/pioneer_p3dx.ini on
/// pioneer_office seeds 1-10: 33 of the 35 stretches the anchored count misses have such a
/// landmark, 0.15-0.36 m off the face by the pose error when it was mapped).
nlohmann::json wallsJson(const sim::World& world, const std::vector<Pose2>& truth, const Pose2& odometryStart,
                         const std::vector<Pose2>& ekf, const std::vector<results::Landmark>& map,
                         const std::vector<eval::TrueFrameReading>& lineReadings)
{
  std::vector<eval::TrueFace> faces;
  for (const auto& wall : world.walls()) faces.push_back({wall.from, wall.to});
  const auto cm = [](double v) { return std::round(v * 100) / 100; };
  const auto unmapped = [&](const eval::WallCoverage& coverage) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& st : coverage.stretches)
      if (!st.mapped) out.push_back({cm(st.from.x), cm(st.from.y), cm(st.to.x), cm(st.to.y)});
    return out;
  };
  const Pose2 anchor = compose(truth.front(), between(odometryStart, Pose2(0, 0, 0)));
  const eval::WallCoverage anchored = wallCoverage(faces, truth, anchor, map);
  // How far the line landmarks' seen extents reach past the true faces (issue 12 item 6).
  const eval::LineExtentAgreement extents = eval::lineExtentAgreement(faces, mapLinesInWorld(anchor, map));
  const Pose2 alignment = eval::alignPositions(ekf, truth);
  const eval::WallCoverage aligned = wallCoverage(faces, truth, alignment, map);
  const eval::LineExtentAgreement alignedExtents =
      eval::lineExtentAgreement(faces, mapLinesInWorld(alignment, map));
  // Which landmark each stretch is, from its own readings placed at the true poses (no map
  // frame: eval::wallCoverageByReadings). Not measured with line_updates = features (no line
  // readings).
  const eval::WallCoverage byReadings = eval::wallCoverageByReadings(faces, truth, lineReadings);
  // The stretches the anchored count misses although a landmark's readings are theirs: where
  // that landmark lies in the anchored frame, off the face's line at the stretch's midpoint
  // (the pose error when it was mapped) and turned from it. Both lists hold the same stretches
  // in the same order (one definition, the same path).
  nlohmann::json offTheFace = nlohmann::json::array();
  const std::vector<eval::MapLine> anchoredLines = mapLinesInWorld(anchor, map);
  for (std::size_t k = 0; k < anchored.stretches.size() && k < byReadings.stretches.size(); ++k)
  {
    const eval::WallStretch& a = anchored.stretches[k];
    const eval::WallStretch& r = byReadings.stretches[k];
    if (a.mapped || !r.mapped) continue;
    for (const eval::MapLine& line : anchoredLines)
    {
      if (line.id != r.mapLineId) continue;
      const Point2 mid((a.from.x + a.to.x) / 2, (a.from.y + a.to.y) / 2);
      const double faceNormal = std::atan2(a.to.x - a.from.x, -(a.to.y - a.from.y));
      const double turn = std::abs(angleDifference(line.alpha, faceNormal));
      offTheFace.push_back(
          {{"stretch", {cm(a.from.x), cm(a.from.y), cm(a.to.x), cm(a.to.y)}},
           {"landmark", line.id},
           {"offset_m", cm(mid.x * std::cos(line.alpha) + mid.y * std::sin(line.alpha) - line.rho)},
           {"angle_deg", std::round(radToDeg(std::min(turn, kPi - turn)) * 100) / 100}});
    }
  }
  return {{"stretches", anchored.stretches.size()},
          {"mapped", anchored.mapped},
          {"mapped_fraction", anchored.mappedFraction},
          {"length_m", cm(anchored.length)},
          {"mapped_length_m", cm(anchored.mappedLength)},
          {"unmapped", unmapped(anchored)},
          {"aligned",
           {{"mapped", aligned.mapped},
            {"mapped_fraction", aligned.mappedFraction},
            {"mapped_length_m", cm(aligned.mappedLength)},
            {"unmapped", unmapped(aligned)}}},
          // Null when no reading updated a wall (line_updates = features): not measured.
          {"by_readings", lineReadings.empty()
                              ? nlohmann::json(nullptr)
                              : nlohmann::json{{"mapped", byReadings.mapped},
                                               {"mapped_fraction", byReadings.mappedFraction},
                                               {"mapped_length_m", cm(byReadings.mappedLength)},
                                               {"line_readings", lineReadings.size()},
                                               {"unmapped", unmapped(byReadings)},
                                               {"anchored_misses_off_the_face", offTheFace}}},
          {"line_extents",
           {{"lines", extents.lines},
            {"extent_m", cm(extents.extentLength)},
            {"off_faces_m", cm(extents.offFaces)},
            {"faces_mapped", extents.facesMapped},
            {"faces_mapped_several_times", extents.facesMappedSeveralTimes},
            {"aligned",
             {{"off_faces_m", cm(alignedExtents.offFaces)},
              {"faces_mapped", alignedExtents.facesMapped},
              {"faces_mapped_several_times", alignedExtents.facesMappedSeveralTimes}}}}}};
}

void saveOptions(const SlamStageOptions& options, mrpt::config::CConfigFileBase& target, bool withBaseline)
{
  options.detectors.saveTo(target);
  options.slam.saveToConfigFile(target, "slam");
  options.odometryNoise.saveToConfigFile(target, "odometry_noise");
  options.outputPose.saveToConfigFile(target, "output_pose");
  if (withBaseline) options.mrptBaseline.saveToConfigFile(target, "slam_mrpt_baseline");
}

struct RunTimes
{
  double detectMs = 0, slamMs = 0, baselineMs = 0;
};
}  // namespace

SlamStageOptions loadSlamOptions(const std::string& path)
{
  SlamStageOptions options;
  loadConfigFile("slam", path, [&](const mrpt::config::CConfigFileBase& file) {
    options.detectors = detect::DetectorOptions::fromConfig(file);
    options.slam.loadFromConfigFile(file, "slam");
    options.odometryNoise.loadFromConfigFile(file, "odometry_noise");
    options.outputPose.loadFromConfigFile(file, "output_pose");
    options.mrptBaseline.loadFromConfigFile(file, "slam_mrpt_baseline");
  });
  return options;
}

void requireMrptPeer(const std::string& command)
{
  try
  {
    slam::loadMrptStockPeer();
  }
  catch (const slam::MrptPeerUnavailable& e)
  {
    throw InputError(command + ": " + e.what());
  }
}

SlamOutcome slamStage(const io::Run& finished, const std::string& rawlogPath, const std::string& configPath,
                      const SlamStageOptions& options, const Detection* detection, bool withBaseline,
                      const std::string& outDir, bool keepRecords, const SlamStart& start)
{
  // The peer first: without its module, fail before any output.
  std::optional<slam::MrptStockBaseline> baseline;
  if (withBaseline)
  {
    try
    {
      baseline.emplace(options.mrptBaseline, options.odometryNoise.model);
    }
    catch (const slam::MrptPeerUnavailable& e)
    {
      throw InputError(std::string("slam: ") + e.what());
    }
  }
  // Followed: the steps as they arrive, gathered here; otherwise the finished run's.
  io::Run followed;
  const io::Run& input = start.follow ? followed : finished;
  const std::vector<Step>& steps = input.steps;
  std::filesystem::create_directories(outDir);
  const std::string dir = outDir + "/";
  std::vector<Pose2> truth = truthOf(steps);  // followed: grows with the steps

  SlamOutcome outcome;
  slam::RecordFiles files(dir, truth, keepRecords ? &outcome.records : nullptr);
  if (!start.follow)
  {
    std::vector<std::size_t> indices;
    for (const Step& s : steps) indices.push_back(s.index);
    files.setStepIndices(std::move(indices));
  }
  slam::SlamRun slamRun(options.slam, options.odometryNoise.model, files,
                        options.outputPose.settings);
  if (start.map)
  {
    try
    {
      slamRun.startFromMap(*start.map, start.localize);
    }
    catch (const std::invalid_argument& e)
    {
      throw InputError("slam: --map " + start.mapFile + ": " + e.what());
    }
  }
  std::optional<detect::FeatureDetector> detector;
  if (!detection) detector.emplace(options.detectors);
  std::optional<std::ofstream> live;
  if (start.follow) live.emplace(dir + "ekf_live.tum");
  RunTimes times;
  AutoSettingsTally autoTally;  // what the auto settings became
  if (detection) times.detectMs = detection->milliseconds;
  using Clock = std::chrono::steady_clock;
  try
  {
    for (std::size_t k = 0;; ++k)
    {
      if (start.follow)
      {
        std::optional<Step> step = start.follow->next();
        if (!step) break;
        if (k > 0 && step->truth.has_value() != !truth.empty())
          throw InputError("slam: " + rawlogPath + ": step " + std::to_string(step->index) +
                           (step->truth ? " has a true pose, the first step had none"
                                        : " has no true pose, the first step had one"));
        if (step->truth) truth.push_back(*step->truth);
        files.addStepIndex(step->index);
        followed.steps.push_back(std::move(*step));
      }
      else if (k == steps.size())
        break;
      const auto t0 = Clock::now();
      std::optional<detect::StepFeatures> detected;
      if (detector) detected = detector->process(steps[k]);
      const detect::StepFeatures& features = detected ? *detected : detection->features.at(k);
      const auto t1 = Clock::now();
      slamRun.process(features);
      autoTally.add(features);
      const auto t2 = Clock::now();
      if (baseline) baseline->process(features);
      const auto t3 = Clock::now();
      times.detectMs += std::chrono::duration<double, std::milli>(t1 - t0).count();
      times.slamMs += std::chrono::duration<double, std::milli>(t2 - t1).count();
      times.baselineMs += std::chrono::duration<double, std::milli>(t3 - t2).count();
      if (live) *live << results::tumLine({steps[k].time, files.ekf().back()}) << std::flush;
    }
    if (start.follow) followed.summary = start.follow->summary();
  }
  catch (const io::RawlogError& e)
  {
    throw InputError(std::string("slam: ") + e.what());
  }
  catch (const ReadingStreamError& e)
  {
    throw InputError("slam: " + rawlogPath + ": " + e.what());
  }
  catch (const ConfigError& e)
  {
    throw InputError("slam: " + rawlogPath + ": " + e.what());
  }
  std::vector<Pose2> odometry;
  for (const Step& s : steps) odometry.push_back(s.odometry);
  const bool hasTruth = !truth.empty();

  slamRun.finish();  // the final merge pass, before the map and the records are written
  const std::vector<Pose2>& ekf = files.ekf();
  files.commit();
  results::writeTum(dir + "odometry.tum", stamped(steps, odometry));
  if (hasTruth) results::writeTum(dir + "ground_truth.tum", stamped(steps, truth));
  std::vector<Pose2> stock;
  if (baseline)
  {
    for (const auto& p : baseline->trajectory()) stock.push_back(p.pose);
    results::writeTum(dir + "mrpt_stock.tum", stamped(steps, stock));
  }
  outcome.map = slamRun.map();
  results::writeMapJson(dir + "map.json", outcome.map);
  mrpt::config::CConfigFileMemory effective;
  saveOptions(options, effective, withBaseline);
  const nlohmann::json resolved = resolvedSlamJson(autoTally, options.detectors.tbf, options.slam);
  writeTextFileAtomically(dir + "config.ini",
                          effective.getContent() + resolvedText(resolved, "; resolved on this run: "));

  const auto& counts = slamRun.counts();
  nlohmann::json& metrics = outcome.metrics.document;
  metrics["steps"] = steps.size();
  metrics["rawlog"] = rawlogPath;
  if (start.map) metrics["start_map"] = {{"file", start.mapFile}, {"localize", start.localize}};
  if (hasTruth)
  {
    outcome.metrics.setTrajectory("odometry", eval::trajectoryFigures(odometry, truth));
    outcome.metrics.setTrajectory("ekf", eval::trajectoryFigures(ekf, truth));
    outcome.metrics.setTrajectory("output", eval::trajectoryFigures(files.output(), truth));
    const eval::NeesSummary n = eval::summariseNees(files.nees());
    metrics["nees"] = {{"mean", n.mean},
                       {"lower_bound_95", n.lowerBound},
                       {"upper_bound_95", n.upperBound},
                       {"samples", n.samples},
                       {"fraction_inside_step_bounds", n.fractionInsideStepBounds},
                       {"step_lower_bound_95", n.stepLowerBound},
                       {"step_upper_bound_95", n.stepUpperBound},
                       {"dof", 3},
                       {"note", "bounds of the mean treat the run's steps as independent samples"}};
    if (baseline) outcome.metrics.setTrajectory("mrpt_stock", eval::trajectoryFigures(stock, truth));
    if (input.summary.scenarioText)
    {
      try
      {
        const sim::Scenario scenario = sim::Scenario::fromText(*input.summary.scenarioText, rawlogPath);
        metrics["walls"] = wallsJson(scenario.world(), truth, odometry.front(), ekf, outcome.map,
                                     lineReadingsAtTruth(dir, truth, outcome.map));
      }
      catch (const sim::ScenarioError& e)
      {
        throw InputError(std::string("slam: the rawlog's embedded scenario: ") + e.what());
      }
    }
  }
  // The navigation output pose (output.tum): how often it jumped onto the EKF's pose.
  metrics["output_pose"] = {
      {"correction",
       toString(options.outputPose.settings.correction, slam::kOutputCorrectionNames)},
      {"resets", files.outputResets()}};
  // No feature update, no fraction: null (the summary prints "-"), not 0 (none inside). Raw
  // readings are gated inside 2 sigma, so only features count in the fraction.
  metrics["innovation"] = {{"within_2sigma", files.innovationRows() > files.readingRows()
                                                 ? nlohmann::json(files.innovationsWithin())
                                                 : nlohmann::json(nullptr)},
                           {"updates", files.innovationRows()},
                           {"reading_updates", files.readingRows()}};
  // Per landmark type: the fraction of the innovations (features' components and readings)
  // inside their bounds alone, without the counts of correlated measurements (about 0.95 for a
  // consistent filter: Innovation::bound2SigmaAlone); and the readings' innovation / sigma as
  // updated, 0.87 for a consistent filter (a normal truncated at the 1.96-sigma gate), far
  // less when the count widened it. Null with none.
  for (const auto& [name, type] : {std::pair{"points", results::LandmarkType::Point},
                                   std::pair{"lines", results::LandmarkType::Line}})
  {
    metrics["innovation"]["within_2sigma_alone"][name] =
        files.components(type) ? nlohmann::json(files.withinAlone(type)) : nlohmann::json(nullptr);
    metrics["innovation"]["reading_rms_normalised"][name] =
        files.readingRows(type) ? nlohmann::json(files.readingRmsNormalised(type)) : nlohmann::json(nullptr);
    metrics["innovation"]["reading_rms_alone"][name] =
        files.readingRows(type) ? nlohmann::json(files.readingRmsAlone(type)) : nlohmann::json(nullptr);
  }
  // What a consistent filter gives there: its innovation / own sigma is normal, kept inside the
  // 1-dof gate of the type's probability (a point reading gated on its counted variance is not
  // truncated at its own: no such figure).
  metrics["innovation"]["reading_rms_alone_if_consistent"] = {
      {"points", options.slam.pointReadingGate == slam::PointReadingGate::Own
                     ? nlohmann::json(eval::truncatedNormalRms(options.slam.pointReadingChi2Probability))
                     : nlohmann::json(nullptr)},
      {"lines", eval::truncatedNormalRms(options.slam.readingChi2Probability)}};
  std::size_t points = 0, lines = 0;
  for (const auto& l : outcome.map) (l.type == results::LandmarkType::Point ? points : lines)++;
  metrics["landmarks"] = {{"points", points}, {"lines", lines}};
  if (baseline) metrics["landmarks"]["mrpt_stock_points"] = baseline->landmarkCount();
  // The odometry's turn-scale error the filter learned (a reported turn d is taken as
  // d (1 + s)): a wrong value here explains heading drift during turns.
  metrics["turn_scale_error"] = {{"estimate", slamRun.turnScaleError()},
                                 {"sigma", slamRun.turnScaleErrorSigma()}};
  // The odometry's heading drift per metre the filter learned (a forward increment dx turns
  // the robot by c dx): unequal wheel radii, a slow curve on every straight drive.
  metrics["heading_drift_rad_per_m"] = {{"estimate", slamRun.headingDrift()},
                                        {"sigma", slamRun.headingDriftSigma()}};
  // The sonar's range scale error the filter learned from raw readings (a reading of
  // geometric range d is taken as d (1 + k)); at its prior when no reading updates.
  metrics["range_scale_error"] = {{"estimate", slamRun.rangeScaleError()},
                                  {"sigma", slamRun.rangeScaleErrorSigma()}};
  metrics["associations"] = {{"point_updates", counts.pointUpdates},
                             {"line_updates", counts.lineUpdates},
                             {"points_initialised", counts.pointsInitialised},
                             {"lines_initialised", counts.linesInitialised},
                             {"new_wall_pieces_joined", counts.newWallPiecesJoined},
                             {"points_detected", counts.pointsOffered},
                             {"lines_detected", counts.linesOffered},
                             {"points_paired", counts.pointsPaired},
                             {"lines_paired", counts.linesPaired},
                             {"rows", files.associationRows()}};
  const double n = double(std::max<std::size_t>(1, steps.size()));
  metrics["timing"] = {{"ms_per_step", times.slamMs / n}, {"detect_ms_per_step", times.detectMs / n}};
  if (baseline) metrics["timing"]["mrpt_stock_ms_per_step"] = times.baselineMs / n;
  metrics["config"] = configAsJson(effective);
  metrics["config"]["file"] = configPath;
  metrics["resolved"] = resolved;
  results::writeMetricsJson(dir + "metrics.json", outcome.metrics);
  outcome.pointUpdates = counts.pointUpdates;
  outcome.lineUpdates = counts.lineUpdates;
  return outcome;
}

smooth::SmoothFolderOptions loadSmoothOptions(const std::string& configPath, const std::string& slamDir)
{
  try
  {
    return smooth::loadSmoothFolderOptions(configPath, slamDir);
  }
  catch (const smooth::SlamFolderError& e)
  {
    throw InputError(std::string("smooth: ") + e.what());
  }
}

smooth::FolderSmoothing smoothStage(const io::Run& run, const std::string& rawlogPath,
                                    const smooth::EkfOutput& ekf, const std::string& outDir,
                                    const smooth::SmoothFolderOptions& options,
                                    smooth::OracleMode oracleMode, results::Metrics& metrics,
                                    const std::function<void(std::size_t, std::size_t)>& progress)
{
  try
  {
    return smooth::smoothEkfOutput(run, rawlogPath, ekf, outDir, options, oracleMode, metrics, progress);
  }
  catch (const smooth::SlamFolderError& e)
  {
    throw InputError(std::string("smooth: ") + e.what());
  }
}

}  // namespace sonarslam::pipeline
