// One filter step against the number of landmarks in the map (10 to 500), for our EKF (both
// update methods) and for MRPT's stock CRangeBearingKFSLAM2D on the same input.
//
// The map is built once per size: N point landmarks on a spiral within 4.5 m of a robot that
// then stands still; each timed step predicts with a zero increment and updates with two
// point observations that match their landmarks exactly, so nothing new enters the map and
// every step does the same work. Run: build-slam/bin/bench_filter_step

#include <sonarslam/core/angle.h>
#include "slam/ekf_slam_filter.h"
#include <sonarslam/slam/mrpt_stock_baseline.h>
#include <sonarslam/slam/slam_options.h>

#include <benchmark/benchmark.h>

#include <cmath>

using namespace sonarslam;
using namespace sonarslam::slam;

namespace
{
std::vector<Eigen::Vector2d> spiral(int n)
{
  // Golden-angle spiral: even density, neighbours about 0.35 m apart for 500 points.
  std::vector<Eigen::Vector2d> points;
  for (int k = 0; k < n; ++k)
  {
    const double r = 0.5 + 4.0 * std::sqrt((k + 0.5) / n), a = k * 2.399963229728653;
    points.emplace_back(r * std::cos(a), r * std::sin(a));
  }
  return points;
}

detect::PointFeature pointAt(const Eigen::Vector2d& p)
{
  detect::PointFeature f;
  f.position = Point2(p.x(), p.y());
  f.covariance = Eigen::Matrix2d::Identity() * 4e-4;
  return f;
}

detect::StepFeatures allPoints(const std::vector<Eigen::Vector2d>& points, std::size_t step)
{
  detect::StepFeatures f;
  f.step = step;
  f.time = 0.1 * double(step);
  for (const auto& p : points) f.points.push_back(pointAt(p));
  return f;
}

detect::StepFeatures twoPoints(const std::vector<Eigen::Vector2d>& points, std::size_t step)
{
  detect::StepFeatures f;
  f.step = step;
  f.time = 0.1 * double(step);
  f.points = {pointAt(points[step % points.size()]), pointAt(points[(step * 7 + 3) % points.size()])};
  return f;
}

void ekfStep(benchmark::State& state, UpdateMethod method,
             JacobianPoint jacobians = JacobianPoint::Current)
{
  const auto points = spiral(int(state.range(0)));
  SlamOptions options;
  options.confirmations = 1;  // the map is built in one step
  options.updateMethod = method;
  options.jacobians = jacobians;
  options.maxPointUpdatesPerStep = 2;
  options.fullHealthCheckEverySteps = 1000000;  // time the filter, not the O(n^3) audit
  EkfSlamFilter filter(options, OdometryNoiseModel{});
  filter.start(Pose2(0, 0, 0));
  filter.processStep(allPoints(points, 0), Eigen::Vector3d::Zero());
  if (filter.landmarkCount() != points.size()) state.SkipWithError("map not built");
  std::size_t step = 1;
  for (auto _ : state)
  {
    const StepReport r = filter.processStep(twoPoints(points, step++), Eigen::Vector3d::Zero());
    benchmark::DoNotOptimize(r.pointUpdates);
  }
  state.counters["landmarks"] = double(filter.landmarkCount());
}

void BM_EkfStepSequential(benchmark::State& state) { ekfStep(state, UpdateMethod::Sequential); }
void BM_EkfStepJoint(benchmark::State& state) { ekfStep(state, UpdateMethod::Joint); }
void BM_EkfStepSequentialFirstEstimates(benchmark::State& state)
{
  ekfStep(state, UpdateMethod::Sequential, JacobianPoint::FirstEstimates);
}

void BM_MrptStockStep(benchmark::State& state)
{
  const auto points = spiral(int(state.range(0)));
  MrptBaselineOptions options;
  options.maxRangeM = 10.0;
  MrptStockBaseline stock(options, OdometryNoiseModel{});
  stock.process(allPoints(points, 0));
  if (stock.landmarkCount() != points.size()) state.SkipWithError("stock map not built");
  std::size_t step = 1;
  for (auto _ : state) stock.process(twoPoints(points, step++));
  state.counters["landmarks"] = double(stock.landmarkCount());
}
}  // namespace

BENCHMARK(BM_EkfStepSequential)->Arg(10)->Arg(50)->Arg(100)->Arg(200)->Arg(500)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_EkfStepSequentialFirstEstimates)->Arg(10)->Arg(50)->Arg(100)->Arg(200)->Arg(500)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_EkfStepJoint)->Arg(10)->Arg(50)->Arg(100)->Arg(200)->Arg(500)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MrptStockStep)->Arg(10)->Arg(50)->Arg(100)->Arg(200)->Arg(500)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
