// sonarslam calibrate --rawlog FILE [--reference truth | --reference FILE.tum] [--config FILE]
//                     [--growth linear|random_walk] [--out FILE.ini]
// sonarslam calibrate --rawlog FILE --reference smoother --slam DIR [--config FILE]
//                     [--growth linear|random_walk] [--out FILE.ini]
//
// Calibration instead of tuning: estimates the [odometry_noise] sigmas (and reports the turn
// scale error and the heading drift) of the robot that recorded FILE, from its odometry
// against a reference trajectory of the same steps:
//   truth     the log's ground truth (a simulated log, or one with a CObservationRobotPose from
//             motion capture);
//   FILE.tum  a trajectory measured independently of the odometry (motion capture, a laser
//             scan matcher);
//   smoother  a log without either (a real robot's): the smoother's solution over DIR, the
//             output of `sonarslam slam` (or `run`) on FILE. Its increments are fitted to this
//             odometry and absorb part of its error (on home_like sigma_theta_per_m 0.003 from
//             the smoother's increments taken as the truth, 0.014 from the truth), so each
//             residual is weighed by its redundancy number (variance component estimation,
//             smooth/residual_calibration.h), and smoothing and fitting are iterated until the
//             fit stops moving. The readings' range noise ([line_detector] range_std_m,
//             range_std_fraction; [slam] point_range_std_m) is fitted the same way from the
//             readings that updated landmarks (readings.csv).
// It fits the odometry noise as a random walk (its sigmas hold at any log rate) unless told
// --growth linear, starting from the prior converted at the log's median increment.
// The turn scale error it measures becomes [slam] initial_turn_scale and initial_sigma_turn_scale
// (its standard error, at least kTurnScaleSigmaFloor), the filter's and the smoother's prior.
// Writes the fitted sections to --out (atomically), else prints them; the table on stdout
// compares the prior (--config's sections, else DIR/config.ini with --slam, else the defaults)
// and the fit.

#include "command.h"

#include <sonarslam/core/atomic_file.h>
#include <sonarslam/core/pose.h>
#include <sonarslam/detect/line_detector.h>
#include <sonarslam/io/rawlog_reader.h>
#include <sonarslam/pipeline/stages.h>
#include <sonarslam/results/tum.h>
#include <sonarslam/slam/odometry_noise_options.h>
#include <sonarslam/slam/slam_options.h>
#include <sonarslam/smooth/odometry_calibration.h>
#include <sonarslam/smooth/residual_calibration.h>
#include <sonarslam/smooth/slam_folder.h>

#include <mrpt/config/CConfigFile.h>
#include <mrpt/config/CConfigFileMemory.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <vector>

namespace sonarslam::cli
{
namespace
{
struct CalibrateArguments
{
  std::string rawlog, reference = "truth", config, out, slamDir;
  /// The model form to fit (`[odometry_noise] growth`): a random walk's sigmas hold at any log
  /// rate, and at the calibration log's own the two forms are the same filter
  /// (docs/calibration.md "The noise's growth").
  std::string growth = "random_walk";
  bool allowTruncated = false;
  /// The INI the priors come from: --config, else the slam run's effective one, else none.
  std::string priorConfig() const
  {
    if (!config.empty() || slamDir.empty()) return config;
    const std::string effective = (std::filesystem::path(slamDir) / "config.ini").string();
    return std::filesystem::exists(effective) ? effective : std::string();
  }
};

/// The range noise the run's readings were weighed with: [line_detector] range_std_m and
/// range_std_fraction, [slam] wall_range_std_m and point_range_std_m.
smooth::RangeNoiseModel rangePrior(const std::string& path)
{
  smooth::RangeNoiseModel model;
  detect::LineDetectorOptions line;
  slam::SlamOptions slam;
  if (!path.empty())
  {
    try
    {
      mrpt::config::CConfigFile file(path);
      line.loadFromConfigFile(file, "line_detector");
      slam.loadFromConfigFile(file, "slam");
    }
    catch (const ConfigError& e)
    {
      throw UsageError(std::string("calibrate: ") + e.what());
    }
  }
  model.stdM = line.rangeStd;
  model.stdFraction = line.rangeStdFraction;
  model.wallExtraM = slam.wallRangeStdM;
  model.pointExtraM = slam.pointRangeStdM;
  return model;
}

slam::OdometryNoiseModel priorModel(const std::string& path)
{
  slam::OdometryNoiseOptions options;
  if (path.empty()) return options.model;
  try
  {
    mrpt::config::CConfigFile file(path);
    options.loadFromConfigFile(file, "odometry_noise");
  }
  catch (const ConfigError& e)
  {
    throw UsageError(std::string("calibrate: ") + e.what());
  }
  return options.model;
}

/// The reference pose of every step: the log's truth, or the TUM file's pose stamped with the
/// step's time (within a millisecond: the smoother writes its poses at the steps' times).
std::vector<Pose2> referencePoses(const CalibrateArguments& args, const std::vector<Step>& steps)
{
  std::vector<Pose2> poses;
  poses.reserve(steps.size());
  if (args.reference == "truth")
  {
    for (const auto& step : steps)
    {
      if (!step.truth)
        throw UsageError("calibrate: " + args.rawlog + ": step " + std::to_string(step.index) +
                         " has no ground truth; give a reference trajectory with --reference "
                         "FILE.tum, measured independently of the odometry (motion capture, a "
                         "laser scan matcher)");
      poses.push_back(*step.truth);
    }
    return poses;
  }
  std::vector<results::StampedPose> tum;
  try
  {
    tum = results::readTum(args.reference);
  }
  catch (const std::runtime_error& e)
  {
    throw UsageError(std::string("calibrate: ") + e.what());
  }
  std::size_t j = 0;
  for (const auto& step : steps)
  {
    while (j < tum.size() && tum[j].time < step.time - 1e-3) ++j;
    if (j == tum.size() || std::abs(tum[j].time - step.time) > 1e-3)
    {
      char time[32];
      std::snprintf(time, sizeof time, "%.3f", step.time);
      throw UsageError("calibrate: " + args.reference + " has no pose at the time of step " +
                       std::to_string(step.index) + " of " + args.rawlog + " (" + time +
                       " s): the reference must be a trajectory of this log's steps");
    }
    poses.push_back(tum[j].pose);
  }
  return poses;
}

/// Whether the prior config's filter linearises with observability-constrained Jacobians
/// ([slam] jacobians), the one measured consistent with the sonar's own reading noise.
bool observabilityConstrained(const std::string& path)
{
  slam::SlamOptions slam;
  if (!path.empty())
  {
    mrpt::config::CConfigFile file(path);
    slam.loadFromConfigFile(file, "slam");  // rangePrior has read it already: no error here
  }
  return slam.jacobians == slam::JacobianPoint::ObservabilityConstrained;
}

/// The least prior sigma calibrate writes for the turn scale error ([slam] initial_sigma_turn_scale):
/// a log pins its own robot's turn scale to a few 1e-4 (office seed 101: 1.6e-4), but another
/// log of the robot turns on another floor, with another load. On the tuning scenes calibrated
/// on their seed 101 (docs/calibration.md, session 26) 0.001 is measured.
constexpr double kTurnScaleSigmaFloor = 0.001;

/// The reading noise the smoother's residuals give, as INI lines: it is the sonar's own (on the
/// simulated logs it matches the simulator's noise). The EKF at the current estimate, weighing
/// each reading with it, measured overconfident (docs/calibration.md "A log without ground truth"), so the
/// lines are commented out unless the prior config's filter is observability-constrained, which
/// stays consistent with it (docs/ekf-slam.md "Consistency: the observability-constrained EKF").
std::string rangeSections(const smooth::RangeCalibration& range, bool consistentFilter)
{
  std::ostringstream text;
  text.precision(6);
  text << "\n; The sonar's reading noise from the smoother's residuals: sigma =\n"
          "; sqrt(range_std_m^2 + (range_std_fraction x range)^2).";
  if (consistentFilter)
    text << " Your config's filter is observability-constrained ([slam] jacobians), which\n"
            "; stays consistent with it (pioneer_office seeds 3-20 calibrated on seed 1: robot NEES\n"
            "; median 2.8; docs/ekf-slam.md \"Consistency: the observability-constrained EKF\").\n";
  else
    text << " Commented out: with it (and the odometry fit) the EKF at the\n"
            "; current estimate was overconfident on pioneer_office (seeds 3-20 calibrated on seed\n"
            "; 1: robot NEES median 6.6 -> 10.6, ATE 0.116 -> 0.118 m; docs/calibration.md \"A log without ground\n"
            "; truth\"). With [slam] jacobians = observability_constrained (and the rules\n"
            "; config/pioneer_p3dx.ini lists with it) it stayed consistent (NEES 2.8): use it there,\n"
            "; or where the EKF's NEES stays in its bounds with it.\n";
  const std::string c = consistentFilter ? "" : "; ";
  for (const char* section : {"line_detector", "motion_lines"})
    text << c << "[" << section << "]\n" << c << "range_std_m = " << range.model.stdM << "\n"
         << c << "range_std_fraction = " << range.model.stdFraction << "\n";
  if (range.pointReadings > 0)
    text << c << "[slam]\n" << c << "point_range_std_m = " << range.model.pointExtraM << "\n";
  return text.str();
}

/// Why a type's range noise terms were kept: "only 24 wall readings, 30 needed", or, where the
/// outliers took the rest, "fewer than 30 of the 40 wall readings left after the outliers".
std::string tooFew(std::size_t seen, const char* type)
{
  const std::string least = std::to_string(smooth::kLeastReadingsToFit);
  if (seen < smooth::kLeastReadingsToFit)
    return "only " + std::to_string(seen) + " " + type + " readings, " + least + " needed";
  return "fewer than " + least + " of the " + std::to_string(seen) + " " + type +
         " readings left after the outliers";
}

std::string iniSection(const slam::OdometryNoiseModel& model, const smooth::OdometryCalibration& fit,
                       const std::optional<smooth::RangeCalibration>& range,
                       const CalibrateArguments& args)
{
  mrpt::config::CConfigFileMemory ini;
  slam::OdometryNoiseOptions options;
  options.model = model;
  options.saveToConfigFile(ini, "odometry_noise");

  std::ostringstream text;
  text.precision(3);
  text << "; sonarslam calibrate --rawlog " << args.rawlog << " --reference " << args.reference
       << (args.slamDir.empty() ? "" : " --slam " + args.slamDir)
       << " --growth " << args.growth << "\n; " << fit.increments
       << " increments, " << fit.distanceM << " m, " << fit.turnedRad * 180 / M_PI << " deg turned; turn scale error " << fit.turnScaleError
       << " (the EKF estimates it: [slam] initial_sigma_turn_scale); heading drift "
       << fit.headingDrift
       << " rad/m (the EKF estimates it when [slam] initial_sigma_heading_drift is about its size "
          "or more)\n; normalised increment error (3 when consistent): prior "
       << fit.normalisedErrorPrior << ", fitted " << fit.normalisedErrorFitted << "\n";
  std::string kept;
  for (std::size_t k = 0; k < slam::kOdometrySigmas; ++k)
    if (!fit.estimated[k]) kept += std::string(kept.empty() ? "" : ", ") + slam::kOdometrySigmaKeys[k];
  if (!kept.empty())
    text << "; kept at the prior's (0 in the prior, or the log says too little of them: fewer "
            "than " << smooth::kMinDegreesOfFreedom << " effective degrees of freedom, or too little "
            "turning): " << kept << "\n";
  if (range)
    text << "; " << range->wallReadings << " wall and " << range->pointReadings
         << " point readings (" << range->outliers << " outliers left out"
         << (range->wallReadings ? "" : "; range_std_m and range_std_fraction kept at the prior's, " +
                                            tooFew(range->wallReadingsSeen, "wall"))
         << (range->pointReadings ? "" : "; point_range_std_m kept at the prior's, " +
                                             tooFew(range->pointReadingsSeen, "point"))
         << "); normalised reading error (1 when consistent): prior "
         << range->normalisedErrorPrior << ", fitted " << range->normalisedErrorFitted << "\n";
  text << ini.getContent();
  const bool consistentFilter = observabilityConstrained(args.priorConfig());
  if (range) text << rangeSections(*range, consistentFilter);
  if (fit.turnsEstimated)
  {
    // The range's [slam] line, when written uncommented, opened the section already.
    const bool slamOpen = range && range->pointReadings > 0 && consistentFilter;
    text << "\n; The turn scale error as the filter's (and the smoother's) prior: measured on this log,\n"
            "; it holds on another of the same robot as far as its wheelbase does (the sigma is the\n"
            "; fit's standard error, at least "
         << kTurnScaleSigmaFloor << ").\n"
         << (slamOpen ? "" : "[slam]\n") << "initial_turn_scale = " << fit.turnScaleError << "\n"
         << "initial_sigma_turn_scale = " << std::max(fit.turnScaleErrorSigma, kTurnScaleSigmaFloor) << "\n";
  }
  return text.str();
}

/// The fit against the smoother's solution over the slam folder (a log without ground truth).
smooth::SmootherCalibration calibrateOnSmoother(const CalibrateArguments& args, const io::Run& run,
                                                const slam::OdometryNoiseModel& prior)
{
  try
  {
    smooth::SmoothFolderOptions options = pipeline::loadSmoothOptions(args.priorConfig(), args.slamDir);
    options.odometryNoise.model = prior;
    const smooth::EkfOutput ekf = smooth::readEkfOutput(args.slamDir);
    smooth::SmootherInput input = smooth::smootherInputOf(run, ekf, options);
    std::cerr << "calibrate: smoothing " << input.initialPoses.size() << " poses, "
              << input.landmarks.size() << " landmarks and " << input.readings.size()
              << " readings until the noise fit settles\n";
    return smooth::calibrateFromSmoother(
        std::move(input), options.smoother, rangePrior(args.priorConfig()), 8,
        [](const smooth::SmootherCalibration& round) {
          // The four sigmas that grow with the motion (the floors are in the final table).
          const auto sigmas = round.odometry.model.sigmas();
          std::cerr << "calibrate: solve " << round.rounds << ":";
          for (std::size_t k = 0; k < slam::kOdometryGrowingSigmas; ++k)
            std::cerr << (k ? ", " : " ") << slam::kOdometrySigmaKeys[k] << " " << sigmas[k];
          if (round.range)
            std::cerr << ", range sigma sqrt(" << round.range->model.stdM << "^2 + ("
                      << round.range->model.stdFraction << " d)^2)";
          std::cerr << " (largest change " << std::lround(100 * round.lastChange) << " %)\n";
        });
  }
  catch (const smooth::SlamFolderError& e)
  {
    throw UsageError("calibrate: " + args.slamDir + ": " + e.what());
  }
  catch (const smooth::CalibrationError& e)
  {
    throw UsageError("calibrate: " + args.rawlog + " with " + args.slamDir + ": " + e.what());
  }
  catch (const pipeline::InputError& e)
  {
    throw UsageError(std::string("calibrate: ") + e.what());
  }
  catch (const std::runtime_error& e)
  {
    throw UsageError("calibrate: " + args.slamDir + ": " + e.what());
  }
}

void printRange(const smooth::RangeNoiseModel& prior, const smooth::RangeCalibration& fit)
{
  std::printf("%-20s %12s %12s\n", "[line_detector]", "prior", "fitted");
  const auto kept = [](std::size_t used, std::size_t seen, const char* type) {
    return used ? std::string() : "  (kept: " + tooFew(seen, type) + ")";
  };
  const std::string walls = kept(fit.wallReadings, fit.wallReadingsSeen, "wall");
  std::printf("%-20s %12.5f %12.5f%s\n", "range_std_m", prior.stdM, fit.model.stdM, walls.c_str());
  std::printf("%-20s %12.5f %12.5f%s\n", "range_std_fraction", prior.stdFraction,
              fit.model.stdFraction, walls.c_str());
  std::printf("%-20s %12.5f %12.5f%s\n", "[slam] point_range_std_m", prior.pointExtraM,
              fit.model.pointExtraM, kept(fit.pointReadings, fit.pointReadingsSeen, "point").c_str());
  std::printf("%zu wall and %zu point readings, %zu outliers left out; normalised reading error, "
              "1 when consistent: prior %.2f, fitted %.2f\n",
              fit.wallReadings, fit.pointReadings, fit.outliers, fit.normalisedErrorPrior,
              fit.normalisedErrorFitted);
}

void calibrate(const CalibrateArguments& args)
{
  const bool onSmoother = args.reference == "smoother";
  if (onSmoother && args.slamDir.empty())
    throw UsageError("calibrate: --reference smoother needs --slam DIR, the output of `sonarslam "
                     "slam --rawlog " + args.rawlog + "` (or of `sonarslam run`)");
  if (!onSmoother && !args.slamDir.empty())
    throw UsageError("calibrate: --slam is for --reference smoother (the reference is " +
                     args.reference + ")");
  slam::OdometryNoiseModel prior = priorModel(args.priorConfig());
  io::RawlogReadOptions readOptions;
  readOptions.allowTruncated = args.allowTruncated;
  io::Run run;
  try
  {
    run = io::readRun(args.rawlog, readOptions);
  }
  catch (const io::RawlogError& e)
  {
    throw UsageError(std::string("calibrate: ") + e.what());
  }
  std::vector<Pose2> odometry;
  for (const auto& step : run.steps) odometry.push_back(step.odometry);
  prior = smooth::inGrowth(prior, *fromString(args.growth, slam::kOdometryNoiseGrowthNames), odometry);

  smooth::OdometryCalibration fit;
  std::optional<smooth::RangeCalibration> range;
  if (onSmoother)
  {
    const smooth::SmootherCalibration found = calibrateOnSmoother(args, run, prior);
    fit = found.odometry;
    range = found.range;
    std::printf("%d smoother solves, %s (largest change of a sigma in the last: %.1f %%)\n",
                found.rounds, found.converged ? "converged" : "NOT converged", 100 * found.lastChange);
  }
  else
  {
    const std::vector<Pose2> reference = referencePoses(args, run.steps);
    try
    {
      fit = smooth::calibrateOdometryNoise(odometry, reference, prior);
    }
    catch (const smooth::CalibrationError& e)
    {
      throw UsageError("calibrate: " + args.rawlog + ": " + e.what());
    }
  }

  // A sigma the log said too little about is the prior's (OdometryCalibration::estimated).
  const auto priorSigmas = prior.sigmas(), fittedSigmas = fit.model.sigmas();
  const auto note = [&](std::size_t k) {
    if (fit.estimated[k]) return std::string();
    // A term the prior does not have gets no degrees of freedom (the linear default's
    // sigma_xy_per_rad: its floor stands for it).
    if (priorSigmas[k] == 0) return std::string("  (kept: 0 in the prior)");
    const std::string key = slam::kOdometrySigmaKeys[k];
    if ((key == "sigma_theta_per_rad" || key == "sigma_xy_per_rad") && !fit.turnsEstimated)
      return std::string("  (kept: too little turning)");
    char text[96];
    std::snprintf(text, sizeof text, "  (kept: %.1f effective degrees of freedom, %.0f needed)",
                  fit.degreesOfFreedom[k], smooth::kMinDegreesOfFreedom);
    return std::string(text);
  };
  std::printf("%-20s %12s %12s\n", "[odometry_noise]", "prior", "fitted");
  std::printf("%-20s %25s\n", "growth", toString(prior.growth, slam::kOdometryNoiseGrowthNames).c_str());
  for (std::size_t k = 0; k < slam::kOdometrySigmas; ++k)
    std::printf(k < slam::kOdometryGrowingSigmas ? "%-20s %12.4g %12.4g%s\n" : "%-20s %12.2e %12.2e%s\n", slam::kOdometrySigmaKeys[k],
                priorSigmas[k], fittedSigmas[k], note(k).c_str());
  std::printf("turn scale error %.4f +- %.4f (%.2f %% of every turn); heading drift %.5f rad/m (%.2f "
              "deg per 10 m); normalised increment error, 3 when consistent: prior %.2f, fitted "
              "%.2f\n",
              fit.turnScaleError, fit.turnScaleErrorSigma, 100 * fit.turnScaleError, fit.headingDrift,
              fit.headingDrift * 10 * 180 / M_PI, fit.normalisedErrorPrior,
              fit.normalisedErrorFitted);
  if (range) printRange(rangePrior(args.priorConfig()), *range);
  const std::string section = iniSection(fit.model, fit, range, args);
  if (args.out.empty())
  {
    std::cout << "\n" << section;
    return;
  }
  writeTextFileAtomically(args.out, section);
  std::cout << "wrote " << args.out << " (add its sections' keys to your --config)\n";
}

const CommandRegistration registration{"calibrate", [](CLI::App& program) {
  auto* command = program.add_subcommand(
      "calibrate",
      "Estimate the [odometry_noise] sigmas, the turn scale error and the heading drift of a "
      "robot's odometry from one of its logs, against the log's ground truth, a reference "
      "trajectory, or (a log without either) the smoother's residuals, which also give the "
      "sonar's reading noise");
  auto args = std::make_shared<CalibrateArguments>();
  command->add_option("--rawlog", args->rawlog, "Input rawlog")->required()->check(CLI::ExistingFile);
  command->add_option("--reference", args->reference,
                      "`truth` (the log's ground truth, the default), a TUM trajectory of the "
                      "log's steps measured independently of the odometry (motion capture, a "
                      "laser scan matcher; not sonarslam's smoother.tum, which is fitted to it), "
                      "or `smoother` (a log without either: the smoother over --slam DIR, its "
                      "residuals corrected for what it absorbs; also fits the range noise)");
  command->add_option("--slam", args->slamDir,
                      "With --reference smoother: the output folder of `sonarslam slam` (or "
                      "`run`) on --rawlog")
      ->check(CLI::ExistingDirectory);
  command->add_option("--config", args->config,
                      "INI whose [odometry_noise] (and reading noise) is the prior (the table's "
                      "first column; converted when --growth names the other form); default with "
                      "--slam: DIR/config.ini")
      ->check(CLI::ExistingFile);
  command->add_option("--growth", args->growth,
                      "The model form to fit, [odometry_noise] growth: linear (an increment's "
                      "sigma in proportion to its length: holds at the log's rate only) or "
                      "random_walk (its variance in proportion: holds at any rate; the default). "
                      "A prior of the other form is converted at the log's median increment")
      ->check(CLI::IsMember([] {
        std::vector<std::string> words;
        for (const auto& name : slam::kOdometryNoiseGrowthNames) words.emplace_back(name.word);
        return words;
      }()));
  command->add_option("--out", args->out, "Write the fitted INI sections here");
  command->add_flag("--allow-truncated", args->allowTruncated,
                    "Use a truncated rawlog up to its break instead of failing");
  command->callback([=] { calibrate(*args); });
}};
}  // namespace
}  // namespace sonarslam::cli
