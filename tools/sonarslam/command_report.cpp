// sonarslam report --slam DIR [--rawlog FILE]: the comparison report of a result folder.

#include "command.h"

#include <sonarslam/report/input_error.h>
#include <sonarslam/report/report_writer.h>
#include <sonarslam/report/true_world.h>

#include <iostream>
#include <stdexcept>

namespace sonarslam::cli
{
namespace
{
report::ReportInputs reportInputs(const std::string& folder, const std::string& rawlog)
{
  report::ReportInputs inputs;
  inputs.folder = folder;
  if (rawlog.empty())
  {
    inputs.worldUnknownBecause = "no --rawlog given";
    return inputs;
  }
  try
  {
    inputs.world = report::trueWorldFromRawlog(rawlog);
  }
  catch (const std::runtime_error& e)  // an unreadable rawlog or a scenario that does not parse
  {
    throw UsageError(std::string("report: ") + e.what());
  }
  if (!inputs.world)
    inputs.worldUnknownBecause = rawlog + " carries no simulator scenario (a real log)";
  return inputs;
}

void run(const std::string& folder, const std::string& rawlog)
{
  report::ReportSummary summary;
  try
  {
    summary = report::writeReport(reportInputs(folder, rawlog));
  }
  catch (const report::ReportInputError& e)
  {
    throw UsageError(std::string("report: ") + e.what());
  }
  for (const auto& path : summary.filesWritten) std::cout << "wrote " << path << "\n";
  for (const auto& figure : summary.figures)
    if (!figure.figure)
      std::cout << "left out " << figure.file << ": " << figure.omittedBecause << "\n";
}

const CommandRegistration registration{"report", [](CLI::App& program) {
  auto* command = program.add_subcommand(
      "report", "Write the comparison report of a result folder: report.html, report.md, PNG "
                "figures (map, trajectories, innovations, pose error, detections) and "
                "scene.3Dscene for SceneViewer3D");
  auto folder = std::make_shared<std::string>();
  auto rawlog = std::make_shared<std::string>();
  command->add_option("--slam", *folder, "The result folder of sonarslam detect/slam/smooth")
      ->required()
      ->check(CLI::ExistingDirectory);
  command->add_option("--rawlog", *rawlog,
                      "The run's rawlog; a simulated one carries the true world to overlay")
      ->check(CLI::ExistingFile);
  command->callback([=] { run(*folder, *rawlog); });
}};
}  // namespace
}  // namespace sonarslam::cli
