// Latency of SonarSlam::processObservation per step (one sonar ring observation: detectors and
// filter), as a robot's loop sees it, on home_like and on home_like with a 500-landmark map.
//
// Each benchmark iteration runs the whole log through a fresh facade and times every
// observation that made a step; the counters are the median, the 99th percentile and the
// maximum of those step times (ms) over all iterations, and the map size at the end. The step
// times are the thread's CPU time (CLOCK_THREAD_CPUTIME_ID), so that other programs sharing
// the cores do not count; wall_p99_ms and wall_max_ms are the wall-clock figures.
//  - BM_FacadeHomeLike: the log as it is (the map it makes, about 30 landmarks).
//  - BM_FacadeHomeLike500: the same log started on a 500-landmark map (loadMap, mapping on):
//    home_like's own map (from a first run) plus point landmarks on a golden-angle spiral
//    12-40 m from the house, beyond the sonars' reach, so the filter carries a 500-landmark
//    state (O(n^2) per update) and JCBB gates every observation against all of them while
//    the associations stay those of the house.
//  - BM_FacadeHomeLike500RareFullCheck: the same with [slam] full_health_check_every_steps =
//    1000000, i.e. without the divergence guard's full covariance check (a copy every 25
//    steps by default, its O(n^3) audit spread over the 24 steps after): the difference to
//    BM_FacadeHomeLike500 is what that check costs per step.
// The first run at 500 landmarks in a process pays the first touch of the fresh memory of the
// 1003x1003 covariance (step 1) and of the full check's copy (step 25): its maximum is those.
// Run: build/bin/bench_facade

#include <sonarslam/sonarslam.h>

#include <benchmark/benchmark.h>
#include <mrpt/config/CConfigFileMemory.h>
#include <mrpt/io/CFileGZInputStream.h>
#include <mrpt/serialization/CArchive.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <time.h>
#include <unistd.h>

namespace
{
const std::string kHomeLike = std::string(SONARSLAM_SOURCE_DIR) + "/datasets/home_like.rawlog";

std::vector<mrpt::obs::CObservation::Ptr> observations(const std::string& path)
{
  mrpt::io::CFileGZInputStream file(path);
  auto archive = mrpt::serialization::archiveFrom(file);
  std::vector<mrpt::obs::CObservation::Ptr> out;
  try
  {
    for (;;)
      if (auto o = std::dynamic_pointer_cast<mrpt::obs::CObservation>(archive.ReadObject()))
        out.push_back(o);
  }
  catch (const mrpt::serialization::CExceptionEOF&)
  {
  }
  return out;
}

const std::vector<mrpt::obs::CObservation::Ptr>& homeLike()
{
  static const auto log = observations(kHomeLike);
  return log;
}

/// home_like's map padded with far point landmarks to `total`, as a map.json; returns its path.
std::string paddedMap(std::size_t total)
{
  sonarslam::SonarSlam mapping{mrpt::config::CConfigFileMemory()};
  for (const auto& o : homeLike()) mapping.processObservation(o);
  const auto dir = std::filesystem::temp_directory_path() /
                   ("sonarslam_bench_facade_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "map.json").string();
  mapping.saveMap(path);
  nlohmann::json map;
  std::ifstream(path) >> map;
  auto& list = map["landmarks"];
  const std::size_t own = list.size();
  for (std::size_t k = own; k < total; ++k)
  {
    const double r = 12.0 + 28.0 * std::sqrt((k - own + 0.5) / double(total - own));
    const double a = double(k) * 2.399963229728653;
    list.push_back({{"id", k},
                    {"type", "point"},
                    {"params", {r * std::cos(a), r * std::sin(a)}},
                    {"covariance", {{0.01, 0.0}, {0.0, 0.01}}},
                    {"observations", 3}});
  }
  std::ofstream(path) << map.dump(1);
  return path;
}

double threadCpuMs()
{
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) * 1e3 + double(t.tv_nsec) * 1e-6;
}

double quantile(std::vector<double> v, double q)
{
  std::sort(v.begin(), v.end());
  return v[std::size_t(q * double(v.size() - 1))];
}

void run(benchmark::State& state, const std::string& map, const std::string& ini)
{
  using Clock = std::chrono::steady_clock;
  std::vector<double> cpuMs, wallMs;
  std::size_t landmarks = 0;
  for (auto _ : state)
  {
    sonarslam::SonarSlam slam{mrpt::config::CConfigFileMemory(ini)};
    if (!map.empty()) slam.loadMap(map, false);
    for (const auto& o : homeLike())
    {
      const std::size_t before = slam.steps();
      const auto w0 = Clock::now();
      const double c0 = threadCpuMs();
      slam.processObservation(o);
      const double c1 = threadCpuMs();
      const auto w1 = Clock::now();
      if (slam.steps() == before) continue;
      cpuMs.push_back(c1 - c0);
      wallMs.push_back(std::chrono::duration<double, std::milli>(w1 - w0).count());
    }
    landmarks = slam.landmarks().size();
    benchmark::DoNotOptimize(landmarks);
  }
  state.counters["steps"] = double(cpuMs.size()) / double(state.iterations());
  state.counters["median_ms"] = quantile(cpuMs, 0.5);
  state.counters["p99_ms"] = quantile(cpuMs, 0.99);
  state.counters["max_ms"] = quantile(cpuMs, 1.0);
  state.counters["wall_p99_ms"] = quantile(wallMs, 0.99);
  state.counters["wall_max_ms"] = quantile(wallMs, 1.0);
  state.counters["landmarks"] = double(landmarks);
}

const std::string& map500()
{
  static const std::string map = paddedMap(500);
  return map;
}

void BM_FacadeHomeLike(benchmark::State& state) { run(state, "", ""); }
void BM_FacadeHomeLike500(benchmark::State& state) { run(state, map500(), ""); }
void BM_FacadeHomeLike500RareFullCheck(benchmark::State& state)
{
  run(state, map500(), "[slam]\nfull_health_check_every_steps = 1000000\n");
}
}  // namespace

BENCHMARK(BM_FacadeHomeLike)->Unit(benchmark::kMillisecond)->Iterations(5);
BENCHMARK(BM_FacadeHomeLike500)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_FacadeHomeLike500RareFullCheck)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_MAIN();
