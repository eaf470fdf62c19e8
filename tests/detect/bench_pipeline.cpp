// The whole pipeline's cost per step on datasets/home_like.rawlog, in one process (Google
// Benchmark; not a ctest): what decoding the log costs against decoding, detecting and the
// EKF, as `sonarslam slam` runs them (tools/sonarslam/command_slam.cpp) with
// config/default.ini. Issue 9's goal: decode + detect + EKF <= 3x decode-only per step.
//
//   BM_PipelineDecode            io::readRun: the rawlog read and the steps assembled
//   BM_PipelineDecodeDetect      + detect::FeatureDetector over every step
//   BM_PipelineDecodeDetectEkf   + slam::SlamRun over every step's features
//
// Each iteration is the whole log; the counter `per_step` is the CPU time per step (s).
// Run: build/bin/bench_pipeline

#include <sonarslam/detect/feature_detector.h>
#include <sonarslam/io/rawlog_reader.h>
#include <sonarslam/slam/odometry_noise_options.h>
#include <sonarslam/slam/slam_options.h>
#include <sonarslam/slam/slam_run.h>

#include <benchmark/benchmark.h>
#include <mrpt/config/CConfigFile.h>

#include <string>

using namespace sonarslam;

namespace
{
const std::string kSource = SONARSLAM_SOURCE_DIR;
const std::string kRawlog = kSource + "/datasets/home_like.rawlog";

/// The options `sonarslam slam --config config/default.ini` runs with.
struct PipelineOptions
{
  detect::DetectorOptions detectors;
  slam::SlamOptions slam;
  slam::OdometryNoiseOptions odometryNoise;
};

const PipelineOptions& options()
{
  static const PipelineOptions loaded = [] {
    mrpt::config::CConfigFile file(kSource + "/config/default.ini");
    PipelineOptions o;
    o.detectors = detect::DetectorOptions::fromConfig(file);
    o.slam.loadFromConfigFile(file, "slam");
    o.odometryNoise.loadFromConfigFile(file, "odometry_noise");
    return o;
  }();
  return loaded;
}

enum class Stages
{
  Decode,
  Detect,
  DetectEkf
};

void runPipeline(benchmark::State& state, Stages stages)
{
  const PipelineOptions& o = options();
  std::size_t steps = 0;
  for (auto _ : state)
  {
    const io::Run run = io::readRun(kRawlog);
    steps = run.steps.size();
    if (stages == Stages::Decode)
    {
      benchmark::DoNotOptimize(run.steps.data());
      continue;
    }
    detect::FeatureDetector detector(o.detectors);
    slam::SlamRun slamRun(o.slam, o.odometryNoise.model);
    for (const Step& step : run.steps)
    {
      const detect::StepFeatures features = detector.process(step);
      benchmark::DoNotOptimize(features.points.data());
      if (stages == Stages::DetectEkf) benchmark::DoNotOptimize(&slamRun.process(features));
    }
  }
  state.counters["steps"] = double(steps);
  // steps x iterations / CPU time, inverted: seconds per step.
  state.counters["per_step"] =
      benchmark::Counter(double(steps), benchmark::Counter::kIsIterationInvariantRate |
                                            benchmark::Counter::kInvert);
}

void BM_PipelineDecode(benchmark::State& state) { runPipeline(state, Stages::Decode); }
void BM_PipelineDecodeDetect(benchmark::State& state) { runPipeline(state, Stages::Detect); }
void BM_PipelineDecodeDetectEkf(benchmark::State& state)
{
  runPipeline(state, Stages::DetectEkf);
}
}  // namespace

BENCHMARK(BM_PipelineDecode)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PipelineDecodeDetect)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PipelineDecodeDetectEkf)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
