// pipeline::run: detect, slam, smooth and report on one rawlog, the rawlog read once, the
// detectors run once, the EKF's results handed to the smoother and the report in memory.
//
// What the later stages are handed is what they would read back from the files the earlier
// ones wrote (trajectories at the TUM files' 9 decimals, features at features.csv's), so that
// `sonarslam run` and the four subcommands one after the other write the same files.

#include <sonarslam/pipeline/stages.h>
#include <sonarslam/report/input_error.h>
#include <sonarslam/report/report_writer.h>
#include <sonarslam/report/result_folder.h>
#include <sonarslam/report/true_world.h>
#include <sonarslam/results/features_csv.h>
#include <sonarslam/results/readings_csv.h>
#include <sonarslam/results/slam_csv.h>
#include <sonarslam/results/tum.h>

#include <mrpt/system/progress.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <unistd.h>

namespace sonarslam::pipeline
{
namespace
{
using Clock = std::chrono::steady_clock;

/// A progress bar on stderr when it is a terminal.
class Progress
{
 public:
  explicit Progress(bool quiet) : show_(!quiet && ::isatty(STDERR_FILENO)) {}

  void stage(std::size_t done, const char* name) const { part(done, 0.0, name); }

  /// Within stage `done` + 1, a share of its work done.
  void part(std::size_t done, double share, const char* name) const
  {
    if (!show_) return;
    std::fprintf(stderr, "\r%s %zu/%zu %-8s %6.1f s ",
                 mrpt::system::progress((double(done) + share) / kStages, 30).c_str(), done, kStages, name,
                 seconds());
    if (done == kStages) std::fprintf(stderr, "\n");
    std::fflush(stderr);
  }

  double seconds() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

 private:
  static constexpr std::size_t kStages = 4;
  bool show_;
  Clock::time_point start_ = Clock::now();
};

/// Poses stamped with their steps' times, as a TUM file holds them.
std::vector<results::StampedPose> asTum(const std::vector<Step>& steps, const std::vector<Pose2>& poses)
{
  std::vector<results::StampedPose> out;
  for (std::size_t k = 0; k < steps.size(); ++k) out.push_back(results::asWrittenToTum({steps[k].time, poses[k]}));
  return out;
}

/// The result folder as report::readResultFolder would read it after the stages wrote it.
report::ResultFolder resultFolder(const RunRequest& request, const io::Run& input, const Detection& detection,
                                  const SlamOutcome& slam, const smooth::FolderSmoothing& smoothing,
                                  const results::Metrics& metrics)
{
  report::ResultFolder folder;
  folder.path = request.outDir;
  std::vector<Pose2> odometry, ekf;
  for (const Step& s : input.steps) odometry.push_back(s.odometry);
  for (const auto& p : slam.records.trajectory) ekf.push_back(p.pose);
  for (const auto& source : report::trajectoryFiles())
  {
    const std::vector<Pose2>* poses = source.key == "odometry"   ? &odometry
                                      : source.key == "ekf"      ? &ekf
                                      : source.key == "output"   ? &slam.records.output
                                      : source.key == "smoother" ? &smoothing.smoother.poses
                                      : source.key == "smoother_oracle" && smoothing.oracle
                                          ? &smoothing.oracle->result.poses
                                          : nullptr;
    report::noteIfMissing(folder, source.file, poses != nullptr);
    if (poses) folder.trajectories.push_back({source, asTum(input.steps, *poses)});
  }
  report::noteIfMissing(folder, "ground_truth.tum", smoothing.truth.has_value());
  if (smoothing.truth) folder.groundTruth = asTum(input.steps, *smoothing.truth);
  folder.ekfMap = slam.map;
  folder.smoothedMap = smoothing.smoother.landmarks;
  folder.innovations = results::innovationLog(slam.records.innovations);
  std::vector<results::PoseCovariance> covariance;
  for (const auto& p : slam.records.trajectory)
    covariance.push_back(results::asWrittenToCsv(results::PoseCovariance{p.step, p.time, p.covariance}));
  folder.ekfCovariance = std::move(covariance);
  folder.metrics = metrics.document;
  folder.detection = detection.summary;
  folder.features = results::worldFeatures(detection.features);
  return folder;
}

report::ReportInputs reportInputs(const RunRequest& request, const io::Run& input)
{
  report::ReportInputs inputs;
  inputs.folder = request.outDir;
  if (!input.summary.scenarioText)
  {
    inputs.worldUnknownBecause = request.rawlogPath + " carries no simulator scenario (a real log)";
    return inputs;
  }
  try
  {
    inputs.world = report::trueWorldFromScenarioText(*input.summary.scenarioText, request.rawlogPath);
  }
  catch (const std::runtime_error& e)  // a scenario that does not parse
  {
    throw InputError(std::string("report: ") + e.what());
  }
  return inputs;
}
}  // namespace

RunSummary run(const RunRequest& request)
{
  const Progress progress(request.quiet);
  // Every option first: a configuration error stops the run before any output.
  const DetectOptions detectOptions = loadDetectOptions(request.configPath);
  const SlamStageOptions slamOptions = loadSlamOptions(request.configPath);
  if (request.mrptBaseline) requireMrptPeer("run");
  progress.stage(0, "detect");
  const io::Run input = readRawlog("run", request.rawlogPath, request.allowTruncated);
  std::filesystem::create_directories(request.outDir);
  const Detection detection = detectStage(input, request.rawlogPath, detectOptions, "", request.outDir);

  progress.stage(1, "slam");
  const SlamOutcome slam = slamStage(input, request.rawlogPath, request.configPath, slamOptions, &detection,
                                     request.mrptBaseline, request.outDir, true);

  progress.stage(2, "smooth");
  // Read after slam: without --config the smoother takes its options from the config.ini
  // slam wrote (as `sonarslam smooth --slam DIR` does).
  const smooth::SmoothFolderOptions smoothOptions = loadSmoothOptions(request.configPath, request.outDir);
  smooth::EkfOutput ekf;
  for (const auto& p : slam.records.trajectory) ekf.trajectory.push_back(results::asWrittenToTum({p.time, p.pose}));
  ekf.map = slam.map;
  for (const auto& a : slam.records.associations) ekf.associations.push_back(results::asWrittenToCsv(a));
  ekf.readings = slam.records.readings;  // 17 digits in readings.csv: they read back exactly
  for (const auto& p : slam.records.trajectory)
    ekf.covariance.push_back(results::asWrittenToCsv(results::PoseCovariance{p.step, p.time, p.covariance}));
  results::applyMerges(ekf.associations, slam.records.merges);
  results::applyMerges(ekf.readings, slam.records.merges);
  RunSummary summary;
  summary.metrics = slam.metrics;
  const smooth::FolderSmoothing smoothing =
      smoothStage(input, request.rawlogPath, ekf, request.outDir, smoothOptions,
                  smooth::OracleMode::WhenPossible, summary.metrics,
                  [&progress](std::size_t solved, std::size_t all) { progress.part(2, double(solved) / all, "causal"); });
  results::writeMetricsJson(request.outDir + "/metrics.json", summary.metrics);

  progress.stage(3, "report");
  try
  {
    report::writeReport(reportInputs(request, input),
                        resultFolder(request, input, detection, slam, smoothing, summary.metrics));
  }
  catch (const report::ReportInputError& e)
  {
    throw InputError(std::string("report: ") + e.what());
  }
  progress.stage(4, "done");
  summary.steps = input.steps.size();
  summary.seconds = progress.seconds();
  if (!request.quiet)
    std::printf("%s\nreport: %s/report.html (%.1f s in all)\n", summaryText(summary.metrics).c_str(),
                request.outDir.c_str(), summary.seconds);
  return summary;
}

}  // namespace sonarslam::pipeline
