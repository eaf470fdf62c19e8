// sonarslam import-text: text logs of ranges and poses into an MRPT rawlog.

#include "command.h"

#include <mrpt/config/CConfigFile.h>
#include <sonarslam/io/rawlog_writer.h>
#include <sonarslam/io/text_log_import.h>

#include <iostream>

namespace sonarslam::cli
{
namespace
{
struct ImportArguments
{
  std::string ranges, poses, format, out;
  std::vector<double> headingsDeg;
  double rangeUnit = 0, noEcho = -1;
};

io::TextLogFormat formatOf(const ImportArguments& args)
{
  io::TextLogFormat format;
  if (!args.format.empty()) format.loadFromConfigFile(mrpt::config::CConfigFile(args.format));
  if (!args.headingsDeg.empty()) format.sensorHeadingsDeg = args.headingsDeg;
  if (args.rangeUnit > 0) format.rangeUnit = args.rangeUnit;
  if (args.noEcho >= 0) format.noEchoValue = args.noEcho;
  if (format.sensorHeadingsDeg.empty())
    throw UsageError("import-text: give the sensor geometry with --format FILE.ini or --headings");
  return format;
}

void run(const ImportArguments& args)
{
  const auto steps = io::importTextLog(args.ranges, args.poses, formatOf(args));
  io::writeRun(args.out, steps);
  std::cout << "wrote " << steps.size() << " steps of " << steps.front().scan.ring->size()
            << " sonars to " << args.out << "\n";
  // A format file may also hold the run settings its robot needs (the Udacity log's [tbf] and
  // [slam]): the rawlog does not carry them, and the built-in defaults (a 16-sonar ring) find
  // far less on a sparse ring, so say how to use them.
  if (args.format.empty()) return;
  std::string runSections;
  std::vector<std::string> sections;
  mrpt::config::CConfigFile(args.format).getAllSections(sections);
  for (const auto& section : sections)
    if (section != "text_log") runSections += (runSections.empty() ? "[" : ", [") + section + "]";
  if (!runSections.empty())
    std::cout << args.format << " also holds run settings (" << runSections
              << "): give it to detect, slam and run as --config " << args.format << "\n";
}

const CommandRegistration registration{"import-text", [](CLI::App& program) {
  auto* command = program.add_subcommand(
      "import-text",
      "Convert a text log ('timestamp r1..rN' ranges and 'timestamp x y theta' poses) into a "
      "rawlog. Units, the no-echo value and the sensor geometry come from an INI [text_log] "
      "section (see config/udacity_robond_8sonar.ini) and/or the options below.");
  auto args = std::make_shared<ImportArguments>();
  command->add_option("--ranges", args->ranges, "Text file of 'timestamp r1 .. rN' rows")
      ->required()
      ->check(CLI::ExistingFile);
  command->add_option("--poses", args->poses, "Text file of 'timestamp x y theta' rows")
      ->required()
      ->check(CLI::ExistingFile);
  command->add_option("--format", args->format, "INI file with a [text_log] section")
      ->check(CLI::ExistingFile);
  command->add_option("--headings", args->headingsDeg,
                      "Sensor headings in degrees, one per range column (overrides the INI)");
  command->add_option("--range-unit", args->rangeUnit, "Metres per range unit (0.001 for mm)");
  command->add_option("--no-echo", args->noEcho, "Range value (file units) meaning no echo");
  command->add_option("--out", args->out, "Output rawlog")->required();
  command->callback([=] { run(*args); });
}};
}  // namespace
}  // namespace sonarslam::cli
