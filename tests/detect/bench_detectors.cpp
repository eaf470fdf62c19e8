// Per-scan cost of each detector on a 16-sonar ring (Google Benchmark; not a ctest).
//
// The run: the robot drives 0.015 m per scan (0.15 m/s at 10 Hz, the paper's robot) past a
// pole, along a wall; every scan has echoes from both, so the TBF window stays full.
#include <benchmark/benchmark.h>
#include <sonarslam/core/angle.h>
#include <sonarslam/detect/line_detector.h>
#include <sonarslam/detect/tbf_point_detector.h>
#include <sonarslam/detect/triplet_classifier.h>

#include "synthetic_scans.h"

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
const Scene& scene()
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

void benchTbf(benchmark::State& state, TbfOptions tbf, WallRejectionOptions rejection)
{
  TbfPointDetector detector(tbf, rejection);
  const Scene& s = scene();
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
  const Scene& s = scene();
  std::size_t k = 0;
  for (auto _ : state)
  {
    benchmark::DoNotOptimize(detector.detect(s.scans[k]));
    k = (k + 1) % s.scans.size();
  }
}

void BM_LineTangent(benchmark::State& state) { benchLines(state, LineFitMethod::Tangent); }
void BM_LineCenterline(benchmark::State& state) { benchLines(state, LineFitMethod::Centerline); }

void BM_TripletClassifier(benchmark::State& state)
{
  const Scene& s = scene();
  std::size_t k = 0;
  for (auto _ : state)
  {
    benchmark::DoNotOptimize(readingsInSimilarTriplets(s.scans[k], RangeSimilarity{}));
    k = (k + 1) % s.scans.size();
  }
}
}  // namespace

BENCHMARK(BM_TbfDefault);
BENCHMARK(BM_TbfOriginal);
BENCHMARK(BM_TbfLeastSquares);
BENCHMARK(BM_LineTangent);
BENCHMARK(BM_LineCenterline);
BENCHMARK(BM_TripletClassifier);
BENCHMARK_MAIN();
