// sonarslam info FILE.rawlog: what a rawlog holds, in a form a person (or jq) can read.

#include "command.h"

#include <nlohmann/json.hpp>
#include <sonarslam/io/rawlog_reader.h>

#include <sonarslam/core/pose.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <limits>

namespace sonarslam::cli
{
namespace
{
struct RangeStatistics
{
  std::size_t readings = 0, echoes = 0;
  double minimum = std::numeric_limits<double>::infinity(), maximum = 0, sum = 0;
  std::size_t repeated = 0;  ///< Values equal to the same sensor's value in the previous scan.
};

RangeStatistics rangeStatistics(const std::vector<Step>& steps)
{
  RangeStatistics stats;
  const Step* previous = nullptr;
  for (const auto& step : steps)
  {
    if (previous && previous->scan.ranges.size() == step.scan.ranges.size())
      for (std::size_t i = 0; i < step.scan.ranges.size(); ++i)
        stats.repeated += step.scan.ranges[i] == previous->scan.ranges[i];
    previous = &step;
    for (const auto& range : step.scan.ranges)
    {
      ++stats.readings;
      if (!range) continue;
      ++stats.echoes;
      stats.minimum = std::min(stats.minimum, *range);
      stats.maximum = std::max(stats.maximum, *range);
      stats.sum += *range;
    }
  }
  return stats;
}

double pathLength(const std::vector<Step>& steps, bool useTruth)
{
  double length = 0;
  for (std::size_t k = 1; k < steps.size(); ++k)
  {
    const auto& a = useTruth ? *steps[k - 1].truth : steps[k - 1].odometry;
    const auto& b = useTruth ? *steps[k].truth : steps[k].odometry;
    length += planarDistance(a, b);
  }
  return length;
}

/// The median of `values` (0 for none).
double median(std::vector<double> values)
{
  if (values.empty()) return 0.0;
  std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
  return values[values.size() / 2];
}

/// The odometry's median increment: the distance of the steps that move, the turn of those
/// that turn by more than 1 mrad (not a straight drive's heading noise). A linear
/// [odometry_noise] holds at the increment it was calibrated at only.
std::pair<double, double> medianIncrement(const std::vector<Step>& steps)
{
  std::vector<double> distances, turns;
  for (std::size_t k = 1; k < steps.size(); ++k)
  {
    const Pose2 d = between(steps[k - 1].odometry, steps[k].odometry);
    if (std::hypot(d.x, d.y) > 1e-6) distances.push_back(std::hypot(d.x, d.y));
    if (std::abs(d.phi) > 1e-3) turns.push_back(std::abs(d.phi));
  }
  return {median(distances), median(turns)};
}

nlohmann::json describe(const io::Run& run)
{
  const auto& steps = run.steps;
  const bool truth = std::all_of(steps.begin(), steps.end(),
                                 [](const Step& s) { return s.truth.has_value(); });
  const RangeStatistics ranges = rangeStatistics(steps);
  nlohmann::json info;
  info["file"] = run.summary.path;
  info["format"] = run.summary.format;
  info["entries"] = run.summary.entries;
  info["truncated"] = run.summary.truncated;
  if (run.summary.truncated) info["truncation"] = run.summary.truncationReason;
  info["steps"] = steps.size();
  info["duration_s"] = steps.back().time - steps.front().time;
  info["rate_hz"] = steps.size() > 1 ? (steps.size() - 1) / info["duration_s"].get<double>() : 0.0;
  info["observation_classes"] = run.summary.observationClasses;
  info["sensor_labels"] = run.summary.sensorLabels;
  info["sonar_before_odometry_skipped"] = run.summary.sonarBeforeOdometry;
  info["ground_truth"] = truth;
  info["embedded_scenario"] = run.summary.scenarioText.has_value();
  info["odometry_path_m"] = pathLength(steps, false);
  const auto [stepDistance, stepTurn] = medianIncrement(steps);
  info["odometry_step_median_m"] = stepDistance;
  info["odometry_turn_step_median_deg"] = stepTurn * 180.0 / M_PI;
  if (truth) info["true_path_m"] = pathLength(steps, true);
  info["ranges"] = {{"readings", ranges.readings},
                    {"no_echo_fraction", 1.0 - double(ranges.echoes) / ranges.readings},
                    {"min_m", ranges.echoes ? ranges.minimum : 0.0},
                    {"max_m", ranges.maximum},
                    {"mean_m", ranges.echoes ? ranges.sum / ranges.echoes : 0.0},
                    {"repeated_fraction", double(ranges.repeated) / ranges.readings}};
  return info;
}

void printText(const nlohmann::json& info, const SonarRing& ring)
{
  std::cout << std::fixed << std::setprecision(3);
  std::cout << "file:            " << info["file"].get<std::string>() << "\n"
            << "format:          " << info["format"].get<std::string>() << ", "
            << info["entries"] << " entries" << (info["truncated"] ? " (TRUNCATED)" : "") << "\n"
            << "steps:           " << info["steps"] << " over "
            << info["duration_s"].get<double>() << " s (" << info["rate_hz"].get<double>()
            << " Hz)\n"
            << "ground truth:    " << (info["ground_truth"] ? "yes" : "no")
            << (info["embedded_scenario"] ? " (scenario embedded)" : "") << "\n"
            << "odometry path:   " << info["odometry_path_m"].get<double>() << " m\n"
            << "odometry steps:  median " << 1000 * info["odometry_step_median_m"].get<double>()
            << " mm driven, " << info["odometry_turn_step_median_deg"].get<double>()
            << " deg turned (where a step turns; a linear [odometry_noise] holds at the steps it "
               "was calibrated on, growth = random_walk at any)\n";
  if (info.contains("true_path_m"))
    std::cout << "true path:       " << info["true_path_m"].get<double>() << " m\n";
  std::cout << "observations:\n";
  for (const auto& [name, count] : info["observation_classes"].items())
    std::cout << "  " << std::left << std::setw(40) << name << count << "\n";
  std::cout << "sensor labels:\n";
  for (const auto& [name, count] : info["sensor_labels"].items())
    std::cout << "  " << std::left << std::setw(40) << (name.empty() ? "(no label)" : name)
              << count << "\n";
  const auto& r = info["ranges"];
  std::cout << "ranges:          " << r["readings"] << " readings, no echo "
            << 100.0 * r["no_echo_fraction"].get<double>() << " %, echoes "
            << r["min_m"].get<double>() << " .. " << r["max_m"].get<double>() << " m (mean "
            << r["mean_m"].get<double>() << " m)\n";
  const double repeated = r["repeated_fraction"].get<double>();
  std::cout << "repeated values: " << 100.0 * repeated << " % equal the same sonar's value in "
            << "the previous scan"
            << (repeated > 0.3 ? " (a driver publishing each sonar's latest ping, as ARIA and "
                                 "RosAria do: [input] repeated_readings = drop keeps only fresh "
                                 "readings; see config/pioneer_p3dx.ini for the firing order)"
                               : "")
            << "\n"
            << "sonar ring:      " << ring.describe();
}

void run(const std::string& path, bool json, bool allowTruncated)
{
  io::RawlogReadOptions options;
  options.allowTruncated = allowTruncated;
  const io::Run run = io::readRun(path, options);
  const nlohmann::json info = describe(run);
  if (json)
    std::cout << info.dump(2) << "\n";
  else
    printText(info, *run.steps.front().scan.ring);
}

const CommandRegistration registration{"info", [](CLI::App& program) {
  auto* command = program.add_subcommand(
      "info", "Describe a rawlog: steps, duration, observation classes and sensor labels, sonar "
              "ring geometry, range statistics, ground truth");
  auto path = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  auto allowTruncated = std::make_shared<bool>(false);
  command->add_option("rawlog", *path, "The rawlog file")->required()->check(CLI::ExistingFile);
  command->add_flag("--json", *json, "Print JSON instead of text");
  command->add_flag("--allow-truncated", *allowTruncated,
                    "Describe a truncated log up to its break instead of failing");
  command->callback([=] { run(*path, *json, *allowTruncated); });
}};
}  // namespace
}  // namespace sonarslam::cli
