// Per-scan cost of each detector on a 16-sonar ring (Google Benchmark; not a ctest), and of
// the whole detection of a step (readings, TBF, triplet and motion lines) on the 16-ring of
// home_like against the Pioneer's 8-sonar front ring of pioneer_office.
//
// Two inputs: (1) a synthetic run, the robot driving 0.015 m per scan (0.15 m/s at 10 Hz, the
// paper's robot) past a pole, along a wall, so that the TBF window stays full; (2) when the
// simulator is built, the first 1000 steps of the simulated `home_like` run (the paper's
// home-like room with its sonar physics), the realistic mix of walls, corners and legs.
#include <benchmark/benchmark.h>
#include <sonarslam/core/angle.h>
#include <sonarslam/detect/line_detector.h>
#include <sonarslam/detect/tbf_point_detector.h>
#include <sonarslam/detect/triplet_classifier.h>

#include "synthetic_scans.h"

#ifdef SONARSLAM_BENCH_WITH_SIM
#include <mrpt/config/CConfigFile.h>
#include <sonarslam/detect/feature_detector.h>
#include <sonarslam/sim/scenario.h>
#include <sonarslam/sim/simulate.h>
#endif

using namespace sonarslam;
using namespace sonarslam::detect;

namespace
{
struct Scene
{
  std::vector<Pose2> poses;
  std::vector<SonarScan> scans;
};

/// Pole echoes merged with wall echoes (shortest wins), along 600 scans.
const Scene& syntheticScene()
{
  static const Scene built = [] {
    Scene s;
    const auto ring = synthetic::uniformRing();
    for (int k = 0; k < 600; ++k)
    {
      const Pose2 robot(0.015 * k, 0.0, degToRad(0.2 * k));
      SonarScan scan = synthetic::wallEchoScan(ring, robot, 1.5, kPi / 2);
      const SonarScan pole = synthetic::pointEchoScan(ring, robot, {2.0 + 0.01 * k, -1.0});
      for (std::size_t i = 0; i < ring->size(); ++i)
        if (pole.ranges[i] && (!scan.ranges[i] || *pole.ranges[i] < *scan.ranges[i]))
          scan.ranges[i] = pole.ranges[i];
      s.poses.push_back(robot);
      s.scans.push_back(scan);
    }
    return s;
  }();
  return built;
}

#ifdef SONARSLAM_BENCH_WITH_SIM
const Scene& homeLikeScene()
{
  static const Scene built = [] {
    const auto scenario = sim::Scenario::fromFile(std::string(SONARSLAM_SOURCE_DIR) +
                                                  "/datasets/scenarios/home_like.ini");
    const auto steps = sim::simulate(scenario, scenario.defaultSeed());
    Scene s;
    for (std::size_t k = 0; k < steps.size() && k < 1000; ++k)
    {
      s.poses.push_back(steps[k].odometry);
      s.scans.push_back(steps[k].scan);
    }
    return s;
  }();
  return built;
}
#endif

#ifdef SONARSLAM_BENCH_WITH_SIM
/// Whole steps of a committed scenario, and the detector options of its ring's config.
struct StepScene
{
  std::vector<Step> steps;
  detect::DetectorOptions options;
};

const StepScene& stepScene(int which)
{
  static const auto load = [](const char* scenarioName, const char* config) {
    const std::string source = SONARSLAM_SOURCE_DIR;
    const auto scenario =
        sim::Scenario::fromFile(source + "/datasets/scenarios/" + scenarioName + ".ini");
    StepScene s;
    s.steps = sim::simulate(scenario, scenario.defaultSeed());
    if (s.steps.size() > 1500) s.steps.resize(1500);
    s.options = detect::DetectorOptions::fromConfig(
        mrpt::config::CConfigFile(source + "/config/" + config + ".ini"));
    return s;
  };
  static const StepScene homeLike = load("home_like", "default");
  static const StepScene office = load("pioneer_office", "pioneer_p3dx");
  return which == 0 ? homeLike : office;
}

/// One step of the whole detection: repeats dropped, readings timed, TBF, triplet and motion
/// lines. Argument 0: home_like (16 sonars, default.ini); 1: pioneer_office (8 front sonars,
/// sequential firing, pioneer_p3dx.ini).
void BM_DetectStep(benchmark::State& state)
{
  const StepScene& s = stepScene(int(state.range(0)));
  FeatureDetector detector(s.options);
  std::size_t k = 0;
  for (auto _ : state)
  {
    benchmark::DoNotOptimize(detector.process(s.steps[k]));
    if (++k == s.steps.size())
    {
      k = 0;
      detector.reset();
    }
  }
}
#endif

/// The scene a benchmark runs on: 0 = synthetic, 1 = simulated home_like.
const Scene& scene(const benchmark::State& state)
{
#ifdef SONARSLAM_BENCH_WITH_SIM
  if (state.range(0) == 1) return homeLikeScene();
#endif
  (void)state;
  return syntheticScene();
}

void benchTbf(benchmark::State& state, TbfOptions tbf, WallRejectionOptions rejection)
{
  TbfPointDetector detector(tbf, rejection);
  const Scene& s = scene(state);
  std::size_t k = 0;
  for (auto _ : state)
  {
    benchmark::DoNotOptimize(detector.process(s.poses[k], s.scans[k], k));
    if (++k == s.scans.size())
    {
      k = 0;
      detector.reset();
    }
  }
}

void BM_TbfDefault(benchmark::State& state) { benchTbf(state, TbfOptions{}, WallRejectionOptions{}); }

void BM_TbfOriginal(benchmark::State& state)
{
  TbfOptions tbf;
  tbf.stableIntersections = false;
  tbf.windowUpdate = WindowUpdateRule::SensorDisplacement;
  WallRejectionOptions rejection;
  rejection.enabled = false;
  benchTbf(state, tbf, rejection);
}

void BM_TbfLeastSquares(benchmark::State& state)
{
  TbfOptions tbf;
  tbf.estimate = PointEstimateMethod::LeastSquares;
  benchTbf(state, tbf, WallRejectionOptions{});
}

void benchLines(benchmark::State& state, LineFitMethod fit)
{
  LineDetectorOptions options;
  options.fit = fit;
  const LineDetector detector(options);
  const Scene& s = scene(state);
  std::size_t k = 0;
  for (auto _ : state)
  {
    benchmark::DoNotOptimize(detector.detect(s.scans[k]));
    k = (k + 1) % s.scans.size();
  }
}

void BM_LineTangent(benchmark::State& state) { benchLines(state, LineFitMethod::Tangent); }
void BM_LineCenterline(benchmark::State& state) { benchLines(state, LineFitMethod::Centerline); }
void BM_LineHybrid(benchmark::State& state) { benchLines(state, LineFitMethod::Hybrid); }

void BM_TripletClassifier(benchmark::State& state)
{
  const Scene& s = scene(state);
  std::size_t k = 0;
  for (auto _ : state)
  {
    benchmark::DoNotOptimize(readingsInSimilarTriplets(s.scans[k], RangeSimilarity{}));
    k = (k + 1) % s.scans.size();
  }
}
}  // namespace

// Argument: 0 = synthetic scene, 1 = simulated home_like (when built with the simulator).
#ifdef SONARSLAM_BENCH_WITH_SIM
#define SONARSLAM_SCENES ->Arg(0)->Arg(1)
#else
#define SONARSLAM_SCENES ->Arg(0)
#endif
BENCHMARK(BM_TbfDefault) SONARSLAM_SCENES;
BENCHMARK(BM_TbfOriginal) SONARSLAM_SCENES;
BENCHMARK(BM_TbfLeastSquares) SONARSLAM_SCENES;
BENCHMARK(BM_LineTangent) SONARSLAM_SCENES;
BENCHMARK(BM_LineCenterline) SONARSLAM_SCENES;
BENCHMARK(BM_LineHybrid) SONARSLAM_SCENES;
BENCHMARK(BM_TripletClassifier) SONARSLAM_SCENES;
#ifdef SONARSLAM_BENCH_WITH_SIM
BENCHMARK(BM_DetectStep)->Arg(0)->Arg(1);
#endif
BENCHMARK_MAIN();
