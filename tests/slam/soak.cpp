// Soak run (issue 11): a simulated ten-hour log of home_like (the 3 m x 2 m rectangle driven
// 400 times, 360 000 steps at 10 Hz) through the detectors and the EKF-SLAM, as `sonarslam
// slam` runs them: the records stream to their files (slam::RecordFiles, in a temporary
// folder) as they are produced. After every hour of log time it prints the resident memory,
// the open file descriptors, the CPU time per step over that hour, the map size and the records
// written (trajectory, associations, innovations). Not a ctest test (it takes minutes):
//
//     build/bin/soak_slam [HOURS [PLOT.png]] > soak.csv      (default 10 hours, no plot)
//
// With PLOT.png it also draws resident memory and time per step against log time, sampled
// every six minutes of log time (the README's figure, "Hardening"), with the report's plotting layer.
//
// The steps are simulated up front (they are the input, held constant during the run), so the
// memory that grows during the run is the filter's and the records'.
#include <sonarslam/detect/feature_detector.h>
#include <sonarslam/sim/scenario.h>
#include <sonarslam/sim/simulate.h>
#include <sonarslam/slam/odometry_noise_options.h>
#include <sonarslam/slam/slam_options.h>
#include <sonarslam/slam/record_files.h>
#include <sonarslam/slam/slam_run.h>

#include <plot/axes.h>
#include <plot/legend.h>
#include <plot/primitives.h>
#include <plot/style.h>
#include <sonarslam/report/figure.h>

#include <dirent.h>
#include <unistd.h>

#include <ctime>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

using namespace sonarslam;

namespace
{
double residentMb()
{
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);)
    if (line.rfind("VmRSS:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  return 0;
}

int openDescriptors()
{
  int count = 0;
  if (DIR* dir = opendir("/proc/self/fd"))
  {
    while (const dirent* entry = readdir(dir)) count += entry->d_name[0] != '.';
    closedir(dir);
  }
  return count - 1;  // the directory being read
}

/// CPU time of this thread in milliseconds: the time per step without what other processes on
/// a loaded machine take from it (wall-clock time per step varied 2x under a load of 12).
double threadCpuMs()
{
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

/// One sample of the run: log time in hours, resident memory, time per step since the last one.
struct Sample
{
  double hour = 0, residentMb = 0, msPerStep = 0;
};

/// Resident memory (upper panel) and time per step (lower panel) against log time.
void drawPlot(const std::string& path, const std::vector<Sample>& samples)
{
  namespace plot = report::plot;
  cv::Mat image = plot::blankFigure();
  const int hours = int(samples.back().hour + 0.5);
  plot::drawTitle(image, "Soak: home_like, " + std::to_string(hours) +
                             (hours == 1 ? " hour" : " hours") +
                             " of log through the detectors and the EKF");
  const cv::Scalar colours[] = {plot::trajectoryColour("ekf"), plot::trajectoryColour("odometry")};
  for (int panel = 0; panel < 2; ++panel)
  {
    std::vector<Point2> points;
    report::Bounds bounds;
    bounds.include(0, 0);
    for (const auto& sample : samples)
    {
      if (panel == 1 && sample.hour == 0) continue;  // no time per step before the first step
      points.push_back({sample.hour, panel == 0 ? sample.residentMb : sample.msPerStep});
      bounds.include(points.back().x, points.back().y);
    }
    const auto transform = report::WorldToPixel::stretched(
        bounds.padded(0.05, 1.0, 0.1),
        plot::panelArea(report::kFigureWidth, report::kFigureHeight, panel, 2));
    plot::drawAxes(image, transform, "log time [h]",
                   panel == 0 ? "resident memory [MB]" : "CPU time per step [ms]");
    plot::drawPolyline(image, transform, points, colours[panel], 2);
    for (const auto& p : points) plot::drawDot(image, transform, p, 3, colours[panel]);
  }
  plot::drawLegend(image, {{"resident memory (VmRSS), every 6 min of log", colours[0]},
                           {"mean CPU time per step over the 6 min", colours[1]}});
  plot::writePng(path, image);
}
}  // namespace

int main(int argc, char** argv)
{
  const int hours = argc > 1 ? std::stoi(argv[1]) : 10;
  const std::string plotPath = argc > 2 ? argv[2] : "";
  const std::string source = SONARSLAM_SOURCE_DIR;
  std::ifstream file(source + "/datasets/scenarios/home_like.ini");
  std::stringstream text;
  text << file.rdbuf();
  std::string scenarioText = text.str();
  // 907 steps a lap: enough laps for the hours asked.
  const std::string laps = "laps = 5";
  scenarioText.replace(scenarioText.find(laps), laps.size(),
                       "laps = " + std::to_string(hours * 36000 / 900 + 1));
  const auto scenario = sim::Scenario::fromText(scenarioText, "home_like (soak)");
  std::vector<Step> steps = sim::simulate(scenario, scenario.defaultSeed());
  steps.resize(std::min<std::size_t>(steps.size(), std::size_t(hours) * 36000));
  std::cerr << "simulated " << steps.size() << " steps, resident " << residentMb() << " MB\n";

  detect::FeatureDetector detector{detect::DetectorOptions{}};
  const auto folder = std::filesystem::temp_directory_path() / ("sonarslam_soak_" + std::to_string(::getpid()));
  std::filesystem::create_directories(folder);
  const std::vector<Pose2> noTruth;  // as `sonarslam slam` on a log without truth: no nees.csv
  slam::RecordFiles files(folder.string() + "/", noTruth, nullptr);
  slam::SlamRun run(slam::SlamOptions{}, slam::OdometryNoiseOptions{}.model, files);
  std::printf("hour,steps,resident_mb,open_fds,cpu_ms_per_step,point_landmarks,line_landmarks,"
              "trajectory_records,association_records,innovation_records\n");
  const double startMb = residentMb();
  std::printf("0,0,%.1f,%d,,0,0,0,0,0\n", startMb, openDescriptors());
  std::vector<Sample> samples{{0, startMb, 0}};
  double hourStart = threadCpuMs();
  auto sampleStart = hourStart;
  for (std::size_t k = 0; k < steps.size(); ++k)
  {
    run.process(detector.process(steps[k]));
    if ((k + 1) % 3600 == 0)  // six minutes of log at 10 Hz
    {
      const double now = threadCpuMs();
      samples.push_back({(k + 1) / 36000.0, residentMb(), (now - sampleStart) / 3600});
      sampleStart = now;
    }
    if ((k + 1) % 36000 != 0) continue;
    const double now = threadCpuMs();
    const double ms = (now - hourStart) / 36000;
    hourStart = now;
    std::size_t points = 0, lines = 0;
    for (const auto& landmark : run.map())
      (landmark.type == results::LandmarkType::Point ? points : lines)++;
    std::printf("%zu,%zu,%.1f,%d,%.4f,%zu,%zu,%zu,%zu,%zu\n", (k + 1) / 36000, k + 1,
                residentMb(), openDescriptors(), ms, points, lines, files.ekf().size(),
                files.associationRows(), files.innovationRows());
    std::fflush(stdout);
  }
  files.commit();
  std::filesystem::remove_all(folder);
  if (!plotPath.empty()) drawPlot(plotPath, samples);
  return 0;
}
