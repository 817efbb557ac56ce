// Update time of the RBPF (every scan, 181 beams over 180 degrees, 2 threads) for 1, 10, 30 and 100
// particles on a synthetic run through the synthetic room with the benchmark's odometry corruption.
// One iteration = one AddScan; the filter is warmed up on the first 50 scans (a map to match
// against).
#include <benchmark/benchmark.h>

#include <memory>

#include "slam/rbpf.hpp"
#include "slam/synthetic_room.hpp"

namespace {

using testbed::slam::MakeSyntheticRun;
using testbed::slam::RbpfOptions;
using testbed::slam::RbpfSlam;
using testbed::slam::SyntheticRun;

const SyntheticRun& Run() {
  static const SyntheticRun run = MakeSyntheticRun(1500, 1);  // 150 m: several laps
  return run;
}

constexpr std::size_t kWarmup = 50;

std::unique_ptr<RbpfSlam> WarmFilter(int particles, int threads) {
  RbpfOptions o;
  o.particles = particles;
  o.update.every_scan = true;
  auto slam = std::make_unique<RbpfSlam>(o, 42, threads);
  for (std::size_t k = 0; k < kWarmup; ++k) slam->AddScan(Run().scans[k], Run().odometry[k]);
  return slam;
}

void BM_RbpfUpdate(benchmark::State& state) {
  const int particles = static_cast<int>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  const SyntheticRun& run = Run();
  std::unique_ptr<RbpfSlam> slam = WarmFilter(particles, threads);
  std::size_t k = kWarmup;
  for (auto _ : state) {
    if (k == run.scans.size()) {
      state.PauseTiming();
      slam = WarmFilter(particles, threads);
      k = kWarmup;
      state.ResumeTiming();
    }
    benchmark::DoNotOptimize(slam->AddScan(run.scans[k], run.odometry[k]));
    ++k;
  }
  state.counters["particles"] = particles;
  state.counters["resamplings"] = slam->Resamplings();
}

BENCHMARK(BM_RbpfUpdate)
    ->ArgNames({"particles", "threads"})
    ->Args({1, 2})
    ->Args({10, 2})
    ->Args({30, 2})
    ->Args({100, 2})
    ->Args({30, 1})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()  // CPU column: all threads, so a loaded machine does not hide the
                               // cost
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
