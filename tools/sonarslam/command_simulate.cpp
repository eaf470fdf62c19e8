// sonarslam simulate: runs a scenario through the sonar simulator and writes an MRPT rawlog
// with ground truth and the scenario embedded.

#include "command.h"

#include <sonarslam/core/angle.h>
#include <sonarslam/io/rawlog_writer.h>
#include <sonarslam/sim/scenario.h>
#include <sonarslam/sim/simulate.h>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>

namespace sonarslam::cli
{
namespace
{
struct SimulateArguments
{
  std::string scenario, out, format = "observations";
  std::optional<std::uint64_t> seed;
};

void printSummary(const sim::Scenario& scenario, const std::vector<Step>& steps,
                  std::uint64_t seed, const std::string& out)
{
  const Step& last = steps.back();
  double path = 0;
  for (std::size_t k = 1; k < steps.size(); ++k) path += planarDistance(*steps[k - 1].truth, *steps[k].truth);
  std::printf("scenario %s, seed %llu: %zu steps, %.1f s, %.2f m driven\n", scenario.name().c_str(),
              static_cast<unsigned long long>(seed), steps.size(), last.time - steps.front().time,
              path);
  std::printf("final odometry error: x %.1f mm, y %.1f mm, theta %.2f deg\n",
              1000.0 * std::abs(last.odometry.x - last.truth->x),
              1000.0 * std::abs(last.odometry.y - last.truth->y),
              radToDeg(std::abs(angleDifference(last.odometry.phi, last.truth->phi))));
  std::printf("wrote %s\n", out.c_str());
}

void run(const SimulateArguments& args)
{
  const sim::Scenario scenario = sim::Scenario::fromFile(args.scenario);
  const std::uint64_t seed = args.seed.value_or(scenario.defaultSeed());
  const std::vector<Step> steps = sim::simulate(scenario, seed);
  if (steps.empty()) throw UsageError("simulate: scenario " + args.scenario + " gives no steps");
  io::RawlogWriteOptions options;
  options.format = io::parseRawlogFormat(args.format);
  options.scenarioText = scenario.text();
  options.noEchoValue = scenario.physics().reportedValue(std::nullopt);
  io::writeRun(args.out, steps, options);
  printSummary(scenario, steps, seed, args.out);
}

const CommandRegistration registration{"simulate", [](CLI::App& program) {
  auto* command = program.add_subcommand(
      "simulate", "Simulate a scenario (world, sonar ring with echo physics, path, odometry "
                  "errors) and write an MRPT rawlog with ground truth");
  auto args = std::make_shared<SimulateArguments>();
  command->add_option("--scenario", args->scenario, "Scenario file (datasets/scenarios/*.ini)")
      ->required()
      ->check(CLI::ExistingFile);
  command->add_option("--out", args->out, "Output rawlog (gzip-compressed)")->required();
  command->add_option("--seed", args->seed, "Noise seed (default: the scenario's own seed)");
  command->add_option("--format", args->format,
                      "Rawlog layout: 'observations' (CObservationOdometry sequence) or 'sf' "
                      "(CActionRobotMovement2D + CSensoryFrame pairs)")
      ->check(CLI::IsMember({"observations", "sf"}))
      ->capture_default_str();
  command->callback([=] { run(*args); });
}};
}  // namespace
}  // namespace sonarslam::cli
