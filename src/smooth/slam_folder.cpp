#include <mrpt/config/CConfigFile.h>
#include <mrpt/config/CConfigFileMemory.h>
#include <sonarslam/core/atomic_file.h>
#include <sonarslam/core/option_reader.h>
#include <sonarslam/eval/consistency.h>
#include <sonarslam/eval/trajectory_metrics.h>
#include <sonarslam/results/map_json.h>
#include <sonarslam/results/metrics.h>
#include <sonarslam/results/readings_csv.h>
#include <sonarslam/results/slam_csv.h>
#include <sonarslam/results/tum.h>
#include <sonarslam/sim/scenario.h>
#include <sonarslam/slam/slam_options.h>
#include "smooth/run_input.h"
#include <sonarslam/smooth/slam_folder.h>

#include <nlohmann/json.hpp>

#include <filesystem>

namespace sonarslam::smooth
{
namespace
{
namespace fs = std::filesystem;

std::string inputFile(const std::string& slamDir, const std::string& name)
{
  const fs::path path = fs::path(slamDir) / name;
  if (!fs::is_regular_file(path))
    throw SlamFolderError(path.string() + " is missing (run 'sonarslam slam --out " + slamDir +
                          "' first)");
  return path.string();
}

/// The smoother, with inconsistent input reported as bad input.
SmootherResult solve(const SmootherInput& input, const SmootherOptions& options)
{
  try
  {
    return smoothRun(input, options);
  }
  catch (const std::invalid_argument& e)
  {
    throw SlamFolderError(std::string("the slam output is inconsistent: ") + e.what());
  }
}

SmootherInput smootherInput(const io::Run& run, const EkfOutput& ekf, const SmoothFolderOptions& options)
{
  try
  {
    SmootherInput input = makeSmootherInput(run.steps, ekf.trajectory, ekf.trajectoryName, ekf.map,
                                            ekf.associations, options.odometryNoise.model);
    input.readings = ekf.readings;
    checkReadingSteps(run.steps, input.readings);
    return input;
  }
  catch (const std::runtime_error& e)
  {
    throw SlamFolderError(e.what());
  }
}

void writeResult(const io::Run& run, const std::string& slamDir, const SmootherResult& result,
                 const std::string& trajectoryName, const std::string& mapName)
{
  results::writeTum((fs::path(slamDir) / trajectoryName).string(),
               stampedTrajectory(run.steps, result.poses));
  results::writeMapJson((fs::path(slamDir) / mapName).string(), result.landmarks);
}

void writeEffectiveOptions(const std::string& slamDir, const SmoothFolderOptions& options)
{
  mrpt::config::CConfigFileMemory ini;
  options.smoother.saveToConfigFile(ini, "smoother");
  options.oracle.saveToConfigFile(ini, "smoother_oracle");
  options.odometryNoise.saveToConfigFile(ini, "odometry_noise");
  ini.write("slam", "cylinder_view_lag_m", options.smoother.cylinderViewLagM);
  ini.write("slam", "initial_sigma_range_scale", options.smoother.rangeScalePriorStd);
  ini.write("slam", "initial_sigma_turn_scale", options.smoother.turnScalePriorStd);
  ini.write("slam", "initial_turn_scale", options.smoother.turnScalePriorMean);
  ini.write("slam", "initial_sigma_heading_drift", options.smoother.headingDriftPriorStd);
  ini.write("slam", "right_angle_sigma_deg", options.smoother.rightAngleSigmaDeg);
  ini.write("slam", "right_angle_tolerance_deg", options.smoother.rightAngleToleranceDeg);
  ini.write("slam", "right_angle_min_length_m", options.smoother.rightAngleMinLengthM);
  std::string text;
  ini.getContent(text);
  writeTextFileAtomically((fs::path(slamDir) / "smoother_config.ini").string(),
                          "; effective options of the smoother (read from " + options.source +
                              ")\n" + text);
}

std::optional<std::vector<Pose2>> truePoses(const io::Run& run)
{
  std::vector<Pose2> poses;
  for (const auto& step : run.steps)
  {
    if (!step.truth) return std::nullopt;
    poses.push_back(*step.truth);
  }
  return poses;
}

/// The true walls and point reflectors of the scenario a simulated rawlog embeds.
TrueFeatures trueFeaturesOf(const io::Run& run, const std::string& rawlogName)
{
  try
  {
    const sim::Scenario scenario = sim::Scenario::fromText(*run.summary.scenarioText, rawlogName);
    TrueFeatures features;
    for (const auto& wall : scenario.world().walls()) features.walls.push_back({wall.from, wall.to});
    for (const auto& reflector : scenario.world().pointReflectors())
      features.pointReflectors.push_back(reflector.position);
    return features;
  }
  catch (const sim::ScenarioError& e)
  {
    throw SlamFolderError(std::string("the rawlog's embedded scenario: ") + e.what());
  }
}

/// Throws SlamFolderError when the oracle is required but the log cannot support it.
void checkOracleIsPossible(const io::Run& run, const std::string& rawlogName,
                           const std::optional<std::vector<Pose2>>& truth, OracleMode mode)
{
  if (mode != OracleMode::Required || (truth && run.summary.scenarioText)) return;
  throw SlamFolderError("the oracle needs a simulated rawlog with ground truth at every step "
                        "and its embedded scenario; " + rawlogName + " has " +
                        (truth ? "no scenario" : "steps without ground truth"));
}

std::optional<OracleRun> runOracle(const io::Run& run, const std::string& rawlogName,
                                   const std::optional<std::vector<Pose2>>& truth,
                                   const SmootherInput& ekfInput, const SmoothFolderOptions& options,
                                   OracleMode mode)
{
  if (mode == OracleMode::Off || !truth || !run.summary.scenarioText) return std::nullopt;
  OracleRun oracle;
  oracle.associations = assignTrueAssociations(ekfInput.associations, *truth, ekfInput.initialPoses,
                                               trueFeaturesOf(run, rawlogName), options.oracle);
  oracle.readings = assignTrueReadings(ekfInput.readings, *truth, trueFeaturesOf(run, rawlogName),
                                       options.oracle, oracle.associations, ekfInput.landmarks);
  SmootherInput input = ekfInput;
  input.associations = oracle.associations.associations;
  input.landmarks = oracle.associations.landmarks;
  input.readings = oracle.readings.readings;
  oracle.result = solve(input, options.smoother);
  return oracle;
}

nlohmann::json solverMetrics(const SmootherResult& result)
{
  nlohmann::json summary = {{"initial_cost", result.summary.initialCost},
                            {"final_cost", result.summary.finalCost},
                            {"iterations", result.summary.iterations},
                            {"seconds", result.summary.seconds},
                            {"covariance_seconds", result.summary.covarianceSeconds},
                            {"converged", result.summary.converged},
                            {"odometry_factors", result.odometryFactors},
                            {"point_factors", result.pointFactors},
                            {"line_factors", result.lineFactors},
                            {"reading_factors", result.readingFactors},
                            {"right_angle_factors", result.rightAngleFactors}};
  if (result.rangeScaleError) summary["range_scale_error"] = *result.rangeScaleError;
  if (result.rangeScaleErrorSigma) summary["range_scale_error_sigma"] = *result.rangeScaleErrorSigma;
  if (result.turnScaleError) summary["turn_scale_error"] = *result.turnScaleError;
  if (result.headingDrift) summary["heading_drift_rad_per_m"] = *result.headingDrift;
  if (result.finalPoseCovariance)
  {
    const Eigen::Matrix3d& c = *result.finalPoseCovariance;
    summary["final_pose_covariance"] = {{c(0, 0), c(0, 1), c(0, 2)},
                                        {c(1, 0), c(1, 1), c(1, 2)},
                                        {c(2, 0), c(2, 1), c(2, 2)}};
  }
  return summary;
}

/// One pose per sampled step of a causal optimum, stamped with the step's time.
void writeSampled(const io::Run& run, const std::string& slamDir, const CausalOptimum& causal,
                  const std::string& name)
{
  std::vector<results::StampedPose> trajectory;
  for (std::size_t i = 0; i < causal.steps.size(); ++i)
    trajectory.push_back({run.steps.at(causal.steps[i]).time, causal.poses[i]});
  results::writeTum((fs::path(slamDir) / name).string(), trajectory);
}

/// The EKF's robot pose covariance per step (none in folders of runs before
/// ekf_covariance.csv); throws SlamFolderError when it does not fit the run's steps.
std::vector<Eigen::Matrix3d> ekfCovariances(const EkfOutput& ekf, std::size_t steps)
{
  std::vector<Eigen::Matrix3d> out;
  if (ekf.covariance.empty()) return out;
  if (ekf.covariance.size() != steps)
    throw SlamFolderError("ekf_covariance.csv: " + std::to_string(ekf.covariance.size()) +
                          " rows for the run's " + std::to_string(steps) + " steps");
  for (const results::PoseCovariance& row : ekf.covariance) out.push_back(row.covariance);
  return out;
}

/// The mean NEES of `poses` in the EKF's covariance (eval::meanPoseNees); a covariance that is
/// no covariance is the file's fault.
double neesInEkfCovariance(const std::vector<Pose2>& poses, const std::vector<Eigen::Matrix3d>& covariance,
                           const std::vector<Pose2>& truth)
{
  try
  {
    return eval::meanPoseNees(poses, covariance, truth);
  }
  catch (const std::invalid_argument& e)
  {
    throw SlamFolderError(std::string("ekf_covariance.csv: ") + e.what());
  }
}

/// The causal optimum's entry of metrics.json: what was solved and, with truth, the ATE over
/// the sampled steps of every estimate there (the EKF's poses at those steps, `ekf`), and with
/// the EKF's covariance (`covariance`, empty: none) their NEES in it.
nlohmann::json causalMetrics(const FolderSmoothing& folder, const std::vector<Pose2>& ekf,
                             const std::vector<Pose2>& odometry, const std::vector<Eigen::Matrix3d>& covariance)
{
  const CausalOptimum& causal = *folder.causal;
  nlohmann::json entry = {{"every_steps", causal.everySteps},
                          {"samples", causal.steps.size()},
                          {"seconds", causal.seconds + (folder.causalOracle ? folder.causalOracle->seconds : 0.0)},
                          {"converged", causal.converged}};
  if (folder.causalOracle) entry["oracle_converged"] = folder.causalOracle->converged;
  if (!folder.truth) return entry;
  const auto sampled = [&](const std::vector<Pose2>& poses) {
    std::vector<Pose2> out;
    for (const std::size_t k : causal.steps) out.push_back(poses.at(k));
    return out;
  };
  const std::vector<Pose2> truth = sampled(*folder.truth);
  // Each estimate on the sampled steps, by one figure of the trajectory and the truth.
  const auto figuresBy = [&](const auto& figure) {
    nlohmann::json figures = {{"ekf", figure(sampled(ekf))},
                              {"smoother", figure(sampled(folder.smoother.poses))},
                              {"smoother_causal", figure(causal.poses)}};
    if (folder.oracle) figures["smoother_oracle"] = figure(sampled(folder.oracle->result.poses));
    if (folder.causalOracle) figures["smoother_oracle_causal"] = figure(folder.causalOracle->poses);
    return figures;
  };
  const nlohmann::json figures =
      figuresBy([&](const std::vector<Pose2>& poses) { return eval::absoluteTrajectoryRmse(poses, truth); });
  entry["ate_rmse_m"] = figures;
  nlohmann::json ratios;
  for (const auto& [name, value] : figures.items())
    if (name != "ekf" && value.get<double>() > 0) ratios[name] = figures["ekf"].get<double>() / value.get<double>();
  entry["ekf_over"] = ratios;
  // The relative pose error per metre over the pairs of sampled steps 1 m apart (with
  // causal_every_steps = 1 every step's, as rpe_per_m's), the odometry's too: whether the EKF's
  // local motion is worse than the odometry's where any filter's with these measurements would
  // be.
  const auto rpe = [&](const std::vector<Pose2>& poses) {
    return eval::relativePoseError(poses, truth).translationRmse;
  };
  entry["rpe_per_m"] = figuresBy(rpe);
  entry["rpe_per_m"]["odometry"] = rpe(sampled(odometry));
  // Each estimate's error at the sampled steps in the EKF's covariance there: the causal
  // optimum knows what the EKF knew, so a consistent EKF's covariance holds its error as it
  // holds the EKF's own (NEES about 3).
  if (!covariance.empty())
  {
    std::vector<Eigen::Matrix3d> at;
    for (const std::size_t k : causal.steps) at.push_back(covariance.at(k));
    entry["nees_in_ekf_covariance"] =
        figuresBy([&](const std::vector<Pose2>& poses) { return neesInEkfCovariance(poses, at, truth); });
  }
  return entry;
}

nlohmann::json oracleMetrics(const OracleRun& oracle)
{
  nlohmann::json entry = solverMetrics(oracle.result);
  entry["association_errors"] = oracle.associations.associationErrors;
  entry["duplicated_landmarks"] = oracle.associations.duplicatedLandmarks;
  entry["unmatched_observations"] = oracle.associations.unmatched;
  entry["landmarks"] = oracle.associations.landmarks.size();  // with those from readings
  entry["reading_association_errors"] = oracle.readings.associationErrors;
  entry["unmatched_readings"] = oracle.readings.unmatched;
  entry["readings_without_landmark"] = oracle.readings.withoutLandmark;
  entry["landmarks_from_readings"] = oracle.readings.landmarksAdded;
  return entry;
}
}  // namespace

SmoothFolderOptions loadSmoothFolderOptions(const std::string& configPath, const std::string& slamDir)
{
  SmoothFolderOptions options;
  std::string path = configPath;
  if (path.empty() && fs::exists(fs::path(slamDir) / "config.ini"))
    path = (fs::path(slamDir) / "config.ini").string();
  if (path.empty()) return options;
  if (!fs::is_regular_file(path)) throw SlamFolderError("no configuration file '" + path + "'");
  const mrpt::config::CConfigFile ini(path);
  try
  {
    options.smoother.loadFromConfigFile(ini, "smoother");
    options.oracle.loadFromConfigFile(ini, "smoother_oracle");
    options.odometryNoise.loadFromConfigFile(ini, "odometry_noise");
    slam::SlamOptions filter;  // the measurement model the smoother shares with the filter
    filter.loadFromConfigFile(ini, "slam");
    options.smoother.cylinderViewLagM = filter.cylinderViewLagM;
    options.smoother.rangeScalePriorStd = filter.initialSigmaRangeScale;
    options.smoother.turnScalePriorStd = filter.initialSigmaTurnScale;
    options.smoother.turnScalePriorMean = filter.initialTurnScale;
    options.smoother.headingDriftPriorStd = filter.initialSigmaHeadingDrift;
    options.smoother.rightAngleSigmaDeg = filter.rightAngleSigmaDeg;
    options.smoother.rightAngleToleranceDeg = filter.rightAngleToleranceDeg;
    options.smoother.rightAngleMinLengthM = filter.rightAngleMinLengthM;
  }
  catch (const ConfigError& e)
  {
    throw SlamFolderError(e.what());
  }
  options.source = path;
  return options;
}

EkfOutput readEkfOutput(const std::string& slamDir)
{
  if (!fs::is_directory(slamDir)) throw SlamFolderError("no folder '" + slamDir + "'");
  const std::string ekfPath = inputFile(slamDir, "ekf.tum");
  const std::string mapPath = inputFile(slamDir, "map.json");
  const std::string associationsPath = inputFile(slamDir, "associations.csv");
  try
  {
    EkfOutput out;
    out.trajectory = results::readTum(ekfPath);
    out.map = results::readMapJson(mapPath);
    out.associations = results::readAssociationsCsv(associationsPath);
    out.trajectoryName = ekfPath;
    // The raw readings that updated landmarks (absent in folders of older runs).
    const fs::path readings = fs::path(slamDir) / "readings.csv";
    if (fs::exists(readings)) out.readings = results::readReadingsCsv(readings.string());
    const fs::path covariance = fs::path(slamDir) / "ekf_covariance.csv";
    if (fs::exists(covariance)) out.covariance = results::readPoseCovarianceCsv(covariance.string());
    // Landmarks the EKF found to be duplicates and merged (absent in folders of older runs).
    const fs::path merges = fs::path(slamDir) / "merges.csv";
    if (fs::exists(merges))
    {
      const std::vector<results::LandmarkMerge> list = results::readMergesCsv(merges.string());
      results::applyMerges(out.associations, list);
      results::applyMerges(out.readings, list);
    }
    return out;
  }
  catch (const std::runtime_error& e)
  {
    throw SlamFolderError(e.what());
  }
}

SmootherInput smootherInputOf(const io::Run& run, const EkfOutput& ekf,
                              const SmoothFolderOptions& options, std::size_t* featuresReplaced)
{
  SmootherInput input = smootherInput(run, ekf, options);
  // The measurements the EKF used: a landmark's readings in place of its features.
  const std::size_t replaced = useReadingsInPlaceOfFeatures(input);
  if (featuresReplaced) *featuresReplaced = replaced;
  return input;
}

FolderSmoothing smoothEkfOutput(const io::Run& run, const std::string& rawlogName,
                                const EkfOutput& ekf, const std::string& outDir,
                                const SmoothFolderOptions& options, OracleMode oracleMode,
                                results::Metrics& metrics,
                                const std::function<void(std::size_t, std::size_t)>& progress)
{
  FolderSmoothing folder;
  folder.truth = truePoses(run);
  checkOracleIsPossible(run, rawlogName, folder.truth, oracleMode);
  std::size_t replaced = 0;
  const SmootherInput input = smootherInputOf(run, ekf, options, &replaced);
  const std::vector<Eigen::Matrix3d> covariance = ekfCovariances(ekf, input.initialPoses.size());
  folder.smoother = solve(input, options.smoother);
  writeResult(run, outDir, folder.smoother, "smoother.tum", "smoothed_map.json");
  writeEffectiveOptions(outDir, options);
  nlohmann::json solver = {{"smoother", solverMetrics(folder.smoother)}};
  solver["smoother"]["features_replaced_by_readings"] = replaced;

  folder.oracle = runOracle(run, rawlogName, folder.truth, input, options, oracleMode);
  if (folder.oracle)
  {
    writeResult(run, outDir, folder.oracle->result, "smoother_oracle.tum", "smoothed_map_oracle.json");
    solver["smoother_oracle"] = oracleMetrics(*folder.oracle);
  }
  if (options.smoother.causalEverySteps > 0)
  {
    const auto every = std::size_t(options.smoother.causalEverySteps);
    // Both problems' prefixes count towards one progress: the oracle's when it runs.
    const std::size_t n = input.initialPoses.size();
    const std::size_t samples = n >= 2 ? (n - 2) / every + 1 : 1;
    const std::size_t total = folder.oracle ? 2 * samples : samples;
    const auto tell = [&](std::size_t offset) {
      return [&progress, offset, total](std::size_t done, std::size_t) {
        if (progress) progress(offset + done, total);
      };
    };
    folder.causal = smoothCausally(input, options.smoother, every, tell(0));
    writeSampled(run, outDir, *folder.causal, "smoother_causal.tum");
    if (folder.oracle)
    {
      SmootherInput oracleInput = input;
      oracleInput.associations = folder.oracle->associations.associations;
      oracleInput.landmarks = folder.oracle->associations.landmarks;
      oracleInput.readings = folder.oracle->readings.readings;
      folder.causalOracle = smoothCausally(oracleInput, options.smoother, every, tell(samples));
      writeSampled(run, outDir, *folder.causalOracle, "smoother_oracle_causal.tum");
    }
    solver["causal_optimum"] = causalMetrics(folder, input.initialPoses, input.odometry, covariance);
  }
  if (folder.truth && !covariance.empty())
  {
    // The errors of the EKF and of the offline optimum in the EKF's own covariance. The
    // optimum knows more than the EKF did at each step, so with a consistent EKF its NEES
    // there averages at most 3; a run whose optimum is as far out as the EKF is a run the
    // data themselves put off (a heading error before the first landmark, say), not the filter.
    const auto nees = [&](const std::vector<Pose2>& poses) {
      return neesInEkfCovariance(poses, covariance, *folder.truth);
    };
    nlohmann::json entry = {{"ekf", nees(input.initialPoses)}, {"smoother", nees(folder.smoother.poses)}};
    if (folder.oracle) entry["smoother_oracle"] = nees(folder.oracle->result.poses);
    solver["nees"]["in_ekf_covariance"] = entry;
  }
  metrics.merge(solver);
  if (folder.truth)
  {
    metrics.setTrajectory("smoother", eval::trajectoryFigures(folder.smoother.poses, *folder.truth));
    if (folder.oracle)
      metrics.setTrajectory("smoother_oracle",
                            eval::trajectoryFigures(folder.oracle->result.poses, *folder.truth));
  }
  return folder;
}

FolderSmoothing smoothSlamFolder(const io::Run& run, const std::string& rawlogName,
                                 const std::string& slamDir, const SmoothFolderOptions& options,
                                 OracleMode oracleMode)
{
  const EkfOutput ekf = readEkfOutput(slamDir);
  results::Metrics additions;
  FolderSmoothing folder = smoothEkfOutput(run, rawlogName, ekf, slamDir, options, oracleMode, additions);
  results::mergeIntoMetricsJson((fs::path(slamDir) / "metrics.json").string(), additions.document);
  return folder;
}

}  // namespace sonarslam::smooth
