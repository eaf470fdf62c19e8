// One filter step against the number of landmarks in the map (10 to 500), for our EKF (both
// update methods) and for MRPT's stock CRangeBearingKFSLAM2D on the same input.
//
// The map is built once per size: N point landmarks on a spiral within 4.5 m of a robot that
// then stands still; each timed step predicts with a zero increment and updates with two
// point observations that match their landmarks exactly, so nothing new enters the map and
// every step does the same work (point_updates = features). BM_EkfStepSequentialReadings adds a
// 16-sonar ring's readings, each the exact range of the nearest landmark in its cone, and lets
// them update the points (point_updates = readings): the two features then only associate. Run: build-slam/bin/bench_filter_step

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

/// The readings of a 16-sonar ring (22.5 degrees apart, 25-degree beams, on a 0.2 m circle)
/// at the origin: each the exact range of the nearest landmark in its cone, when there is one.
std::vector<detect::RangeReading> ringReadings(const std::vector<Eigen::Vector2d>& points)
{
  std::vector<detect::RangeReading> readings;
  for (int k = 0; k < 16; ++k)
  {
    const double heading = k * kPi / 8, half = degToRad(12.5);
    const Eigen::Vector2d at(0.2 * std::cos(heading), 0.2 * std::sin(heading));
    double nearest = 10.0;
    for (const auto& p : points)
    {
      const Eigen::Vector2d d = p - at;
      if (std::abs(angleDifference(std::atan2(d.y(), d.x()), heading)) <= half) nearest = std::min(nearest, d.norm());
    }
    if (nearest >= 10.0) continue;
    detect::RangeReading r;
    r.sensor = std::size_t(k);
    r.range = nearest;
    r.rangeStd = 0.002 + 0.005 * nearest;
    r.transducer = Pose2(at.x(), at.y(), heading);
    r.aperture = degToRad(25.0);
    r.minRange = 0.1;
    r.maxRange = 10.0;
    readings.push_back(r);
  }
  return readings;
}

/// One step of the filter; with `readings` the step's features come with a ring's readings and
/// point_updates = readings (the readings update the points), otherwise point_updates =
/// features (the two point features update).
void ekfStep(benchmark::State& state, UpdateMethod method,
             JacobianPoint jacobians = JacobianPoint::Current, bool readings = false)
{
  const auto points = spiral(int(state.range(0)));
  SlamOptions options;
  options.pointUpdates = readings ? PointUpdates::Readings : PointUpdates::Features;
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
  const std::vector<detect::RangeReading> ring = readings ? ringReadings(points) : std::vector<detect::RangeReading>{};
  std::size_t pointUpdates = 0, steps = 0;
  for (auto _ : state)
  {
    detect::StepFeatures f = twoPoints(points, step++);
    f.readings = ring;
    const StepReport r = filter.processStep(f, Eigen::Vector3d::Zero());
    pointUpdates += r.pointUpdates;
    ++steps;
    benchmark::DoNotOptimize(r.pointUpdates);
  }
  state.counters["landmarks"] = double(filter.landmarkCount());
  state.counters["point_updates"] = double(pointUpdates) / double(std::max<std::size_t>(steps, 1));
}

void BM_EkfStepSequential(benchmark::State& state) { ekfStep(state, UpdateMethod::Sequential); }
void BM_EkfStepJoint(benchmark::State& state) { ekfStep(state, UpdateMethod::Joint); }
void BM_EkfStepSequentialFirstEstimates(benchmark::State& state)
{
  ekfStep(state, UpdateMethod::Sequential, JacobianPoint::FirstEstimates);
}

void BM_EkfStepSequentialReadings(benchmark::State& state)
{
  ekfStep(state, UpdateMethod::Sequential, JacobianPoint::Current, true);
}

void BM_EkfStepSequentialReadingsObservabilityConstrained(benchmark::State& state)
{
  ekfStep(state, UpdateMethod::Sequential, JacobianPoint::ObservabilityConstrained, true);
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
BENCHMARK(BM_EkfStepSequentialReadingsObservabilityConstrained)->Arg(10)->Arg(50)->Arg(100)->Arg(200)->Arg(500)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_EkfStepSequentialReadings)->Arg(10)->Arg(50)->Arg(100)->Arg(200)->Arg(500)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_EkfStepJoint)->Arg(10)->Arg(50)->Arg(100)->Arg(200)->Arg(500)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MrptStockStep)->Arg(10)->Arg(50)->Arg(100)->Arg(200)->Arg(500)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
