// sonarslam run: detect, slam, smooth and report in one go, on one rawlog.
//
// `run` is the composition of the four subcommands: it runs each of them in this process, with
// the arguments a user would type, so a stage behaves exactly as when it is run alone.

#include "command.h"

#include <mrpt/system/progress.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <unistd.h>

namespace sonarslam::cli
{
namespace
{
struct RunArguments
{
  std::string rawlog, config, out;
  bool baseline = false, allowTruncated = false;
};

/// Runs one registered subcommand with `arguments` (as typed after `sonarslam`).
void runSubcommand(const std::vector<std::string>& arguments)
{
  CLI::App program;
  for (const auto& [name, install] : commandRegistry()) install(program);
  std::vector<std::string> reversed(arguments.rbegin(), arguments.rend());  // CLI11's order
  program.parse(reversed);
}

std::vector<std::vector<std::string>> stagesOf(const RunArguments& args)
{
  std::vector<std::string> common;  // options every stage that reads the rawlog takes
  if (!args.config.empty()) common = {"--config", args.config};
  if (args.allowTruncated) common.push_back("--allow-truncated");
  auto with = [](std::vector<std::string> a, const std::vector<std::string>& b) {
    a.insert(a.end(), b.begin(), b.end());
    return a;
  };
  std::vector<std::string> slam = with({"slam", "--rawlog", args.rawlog, "--out", args.out}, common);
  if (args.baseline) slam = with(slam, {"--baseline", "mrpt"});
  return {with({"detect", "--rawlog", args.rawlog, "--out", args.out}, common), slam,
          with({"smooth", "--rawlog", args.rawlog, "--slam", args.out}, common),
          {"report", "--slam", args.out, "--rawlog", args.rawlog}};
}

void showProgress(std::size_t done, std::size_t total, const std::string& stage, double seconds)
{
  if (!::isatty(STDERR_FILENO)) return;
  std::fprintf(stderr, "\r%s %zu/%zu %-8s %6.1f s ", mrpt::system::progress(double(done) / total, 30).c_str(),
               done, total, stage.c_str(), seconds);
  if (done == total) std::fprintf(stderr, "\n");
  std::fflush(stderr);
}

const nlohmann::json* find(const nlohmann::json& json, std::initializer_list<const char*> path)
{
  const nlohmann::json* node = &json;
  for (const char* key : path)
  {
    if (!node->is_object() || !node->contains(key)) return nullptr;
    node = &(*node)[key];
  }
  return node;
}

std::string number(const nlohmann::json& json, std::initializer_list<const char*> path,
                   const char* format)
{
  const nlohmann::json* value = find(json, path);
  if (!value || !value->is_number()) return "-";
  char text[64];
  std::snprintf(text, sizeof text, format, value->get<double>());
  return text;
}

void printSummary(const std::string& out)
{
  std::ifstream in(out + "/metrics.json");
  if (!in) return;
  const nlohmann::json metrics = nlohmann::json::parse(in, nullptr, false);
  if (metrics.is_discarded()) return;
  const char* estimates[] = {"odometry", "ekf", "smoother", "smoother_oracle", "mrpt_stock"};
  bool header = false;
  for (const char* estimate : estimates)
  {
    if (!find(metrics, {"final_pose_error", estimate}) && !find(metrics, {"ate_rmse_m", estimate}))
      continue;
    if (!header)
      std::printf("\n%-16s %10s %10s %10s %10s %10s\n", "estimate", "x [mm]", "y [mm]",
                  "th [deg]", "ATE [m]", "RPE [/m]");
    header = true;
    std::printf("%-16s %10s %10s %10s %10s %10s\n", estimate,
                number(metrics, {"final_pose_error", estimate, "x_mm"}, "%.1f").c_str(),
                number(metrics, {"final_pose_error", estimate, "y_mm"}, "%.1f").c_str(),
                number(metrics, {"final_pose_error", estimate, "theta_deg"}, "%.2f").c_str(),
                number(metrics, {"ate_rmse_m", estimate}, "%.4f").c_str(),
                number(metrics, {"rpe_per_m", estimate}, "%.4f").c_str());
  }
  if (!header) std::printf("\nno ground truth in the log: no error figures\n");
  std::printf("\nlandmarks: %s points, %s lines; innovations inside 2 sigma: %s; %s ms per step\n",
              number(metrics, {"landmarks", "points"}, "%.0f").c_str(),
              number(metrics, {"landmarks", "lines"}, "%.0f").c_str(),
              number(metrics, {"innovation", "within_2sigma"}, "%.3f").c_str(),
              number(metrics, {"timing", "ms_per_step"}, "%.3f").c_str());
  // A map left empty although features were found: say what usually causes it.
  const auto* points = find(metrics, {"landmarks", "points"});
  const auto* lines = find(metrics, {"landmarks", "lines"});
  const auto* detected = find(metrics, {"associations", "lines_detected"});
  const auto* detectedPoints = find(metrics, {"associations", "points_detected"});
  if (points && lines && detected && detectedPoints && points->get<double>() == 0 &&
      lines->get<double>() == 0 && detected->get<double>() + detectedPoints->get<double>() > 0)
    std::printf("\nhint: features were found but no landmark was confirmed. On a sparse ring (8 "
                "sonars, values repeated between pings) a wall is seen once per 0.6 m per sonar: "
                "see config/pioneer_p3dx.ini ([slam] confirmations, tentative_max_age_steps, [tbf] "
                "window_size) and `sonarslam info` for the log's repeated values.\n");
}

void run(const RunArguments& args)
{
  std::filesystem::create_directories(args.out);
  const auto stages = stagesOf(args);
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  for (std::size_t i = 0; i < stages.size(); ++i)
  {
    showProgress(i, stages.size(), stages[i].front(), elapsed());
    runSubcommand(stages[i]);
  }
  showProgress(stages.size(), stages.size(), "done", elapsed());
  printSummary(args.out);
  std::printf("\nreport: %s/report.html (%.1f s in all)\n", args.out.c_str(), elapsed());
}

const CommandRegistration registration{"run", [](CLI::App& program) {
  auto* command = program.add_subcommand(
      "run", "Detect, slam, smooth and report in one go: the whole pipeline on one rawlog");
  auto args = std::make_shared<RunArguments>();
  command->add_option("rawlog", args->rawlog, "Input rawlog")->required()->check(CLI::ExistingFile);
  command->add_option("--config", args->config,
                      "INI configuration (default: the built-in defaults, as config/default.ini)")
      ->check(CLI::ExistingFile);
  command->add_option("--out", args->out, "Output folder")->required();
  command->add_flag("--allow-truncated", args->allowTruncated,
                    "Process a truncated rawlog up to its break instead of failing");
  command->add_flag("--baseline", args->baseline,
                    "Also run MRPT's stock CRangeBearingKFSLAM2D on the point features");
  command->callback([=] { run(*args); });
}};
}  // namespace
}  // namespace sonarslam::cli
