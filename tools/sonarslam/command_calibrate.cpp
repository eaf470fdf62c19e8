// sonarslam calibrate --rawlog FILE [--reference truth | --reference FILE.tum] [--config FILE]
//                     [--out FILE.ini]
//
// Calibration instead of tuning: estimates the [odometry_noise] sigmas (and reports the turn
// scale error) of the robot that recorded FILE, from its odometry against a reference
// trajectory of the same steps: the log's ground truth (a simulated log, or one with a
// CObservationRobotPose from motion capture), or a TUM trajectory measured independently of
// the odometry (motion capture, a laser scan matcher). Not the smoother's trajectory of the
// same log: it is fitted to this odometry, and its increments differ from it by far less than
// the odometry errs (measured on home_like: sigma_theta_per_m 0.003 from smoother.tum against
// 0.014 from the truth). Writes the [odometry_noise] section to --out (atomically), else
// prints it; the table on stdout compares the prior (--config's section, else the defaults)
// and the fit.

#include "command.h"

#include <sonarslam/core/atomic_file.h>
#include <sonarslam/io/rawlog_reader.h>
#include <sonarslam/results/tum.h>
#include <sonarslam/slam/odometry_noise_options.h>
#include <sonarslam/smooth/odometry_calibration.h>

#include <mrpt/config/CConfigFile.h>
#include <mrpt/config/CConfigFileMemory.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

namespace sonarslam::cli
{
namespace
{
struct CalibrateArguments
{
  std::string rawlog, reference = "truth", config, out;
  bool allowTruncated = false;
};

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

std::string iniSection(const slam::OdometryNoiseModel& model, const smooth::OdometryCalibration& fit,
                       const CalibrateArguments& args)
{
  mrpt::config::CConfigFileMemory ini;
  slam::OdometryNoiseOptions options;
  options.model = model;
  options.saveToConfigFile(ini, "odometry_noise");
  std::ostringstream text;
  text.precision(3);
  text << "; sonarslam calibrate --rawlog " << args.rawlog << " --reference " << args.reference
       << "\n; " << fit.increments << " increments, " << fit.distanceM << " m, "
       << fit.turnedRad * 180 / M_PI << " deg turned; turn scale error " << fit.turnScaleError
       << " (the EKF estimates it: [slam] initial_sigma_turn_scale); heading drift "
       << fit.headingDrift
       << " rad/m (the EKF estimates it when [slam] initial_sigma_heading_drift is about its size "
          "or more)\n; normalised increment error (3 when consistent): prior "
       << fit.normalisedErrorPrior << ", fitted " << fit.normalisedErrorFitted << "\n"
       << ini.getContent();
  return text.str();
}

void calibrate(const CalibrateArguments& args)
{
  const slam::OdometryNoiseModel prior = priorModel(args.config);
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
  const std::vector<Pose2> reference = referencePoses(args, run.steps);

  smooth::OdometryCalibration fit;
  try
  {
    fit = smooth::calibrateOdometryNoise(odometry, reference, prior);
  }
  catch (const smooth::CalibrationError& e)
  {
    throw UsageError("calibrate: " + args.rawlog + ": " + e.what());
  }

  std::printf("%-20s %12s %12s\n", "[odometry_noise]", "prior", "fitted");
  std::printf("%-20s %12.5f %12.5f\n", "sigma_xy_per_m", prior.sigmaXyPerM, fit.model.sigmaXyPerM);
  std::printf("%-20s %12.5f %12.5f%s\n", "sigma_theta_per_rad", prior.sigmaThetaPerRad,
              fit.model.sigmaThetaPerRad, fit.turnsEstimated ? "" : "  (kept: too little turning)");
  std::printf("%-20s %12.5f %12.5f\n", "sigma_theta_per_m", prior.sigmaThetaPerM,
              fit.model.sigmaThetaPerM);
  std::printf("%-20s %12.2e %12.2e\n", "sigma_xy_min", prior.sigmaXyMin, fit.model.sigmaXyMin);
  std::printf("%-20s %12.2e %12.2e\n", "sigma_theta_min", prior.sigmaThetaMin,
              fit.model.sigmaThetaMin);
  std::printf("turn scale error %.4f (%.2f %% of every turn); heading drift %.5f rad/m (%.2f "
              "deg per 10 m); normalised increment error, 3 when consistent: prior %.2f, fitted "
              "%.2f\n",
              fit.turnScaleError, 100 * fit.turnScaleError, fit.headingDrift,
              fit.headingDrift * 10 * 180 / M_PI, fit.normalisedErrorPrior,
              fit.normalisedErrorFitted);
  const std::string section = iniSection(fit.model, fit, args);
  if (args.out.empty())
  {
    std::cout << "\n" << section;
    return;
  }
  writeTextFileAtomically(args.out, section);
  std::cout << "wrote " << args.out << " (add its [odometry_noise] section to your --config)\n";
}

const CommandRegistration registration{"calibrate", [](CLI::App& program) {
  auto* command = program.add_subcommand(
      "calibrate",
      "Estimate the [odometry_noise] sigmas, the turn scale error and the heading drift of a "
      "robot's odometry from "
      "one of its logs, against the log's ground truth or a reference trajectory");
  auto args = std::make_shared<CalibrateArguments>();
  command->add_option("--rawlog", args->rawlog, "Input rawlog")->required()->check(CLI::ExistingFile);
  command->add_option("--reference", args->reference,
                      "`truth` (the log's ground truth, the default) or a TUM trajectory of the "
                      "log's steps measured independently of the odometry (motion capture, a "
                      "laser scan matcher; not sonarslam's smoother.tum, which is fitted to it)");
  command->add_option("--config", args->config,
                      "INI whose [odometry_noise] is the prior (floors kept, table's first column)")
      ->check(CLI::ExistingFile);
  command->add_option("--out", args->out, "Write the fitted [odometry_noise] section here");
  command->add_flag("--allow-truncated", args->allowTruncated,
                    "Use a truncated rawlog up to its break instead of failing");
  command->callback([=] { calibrate(*args); });
}};
}  // namespace
}  // namespace sonarslam::cli
