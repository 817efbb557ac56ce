// Off-screen rendering cost of the robot's depth camera in the restaurant scene (OSMesa / llvmpipe,
// CPU only): full 640x480 and 320x240 frames with and without color, bands of rows for the virtual
// scan, and the depth noise model. The scene is scenes/restaurant.xml, or $TESTBED_BENCH_SCENE.
// llvmpipe uses $LP_NUM_THREADS rasteriser threads (default: all cores).
//
//   build/bench/render_bench --benchmark_min_time=2
#include <benchmark/benchmark.h>
#include <time.h>

#include <cstdlib>
#include <memory>
#include <random>
#include <string>

#include "sim/render/depth_noise.hpp"
#include "sim/render/offscreen_renderer.hpp"
#include "sim/simulation.hpp"

namespace {

using testbed::sim::OffscreenRenderer;

std::string ScenePath() {
  const char* env = std::getenv("TESTBED_BENCH_SCENE");
  return env ? env : std::string(TESTBED_SOURCE_DIR) + "/scenes/restaurant.xml";
}

// CPU time of the whole process (the calling thread and llvmpipe's rasteriser threads), seconds. On
// a shared machine it is a steadier measure of a frame's cost than wall time, and it is what a
// frame takes from the 2-core budget.
double ProcessCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// Per-frame counters: frames per second (wall) and CPU milliseconds of all threads per frame.
void SetCounters(benchmark::State& state, double cpu_start) {
  const double frames = static_cast<double>(state.iterations());
  state.counters["fps"] = benchmark::Counter(frames, benchmark::Counter::kIsRate);
  state.counters["cpu_ms_all_threads"] = 1000.0 * (ProcessCpuSeconds() - cpu_start) / frames;
}

// A simulation of the scene and a renderer of its robot camera. Built per benchmark run (outside
// the timed loop): Google Benchmark may call a benchmark function a few times while sizing the run.
struct Fixture {
  std::unique_ptr<testbed::sim::Simulation> sim;
  std::unique_ptr<OffscreenRenderer> renderer;
  std::string error;

  Fixture(int width, int height) {
    testbed::sim::SimulationOptions options;
    options.scene_file = ScenePath();
    sim = testbed::sim::Simulation::Load(options, &error);
    if (!sim) return;
    sim->UpdateKinematics();
    OffscreenRenderer::Options ro;
    ro.width = width;
    ro.height = height;
    renderer = OffscreenRenderer::Create(sim->model(), "xtion", ro, &error);
    testbed::hal::DepthFrame warm_up;  // the first frame compiles llvmpipe's shaders
    if (renderer && !renderer->Render(sim->data(), &warm_up, nullptr, &error)) renderer.reset();
  }
};

// Full frame; arg 0: width (640 or 320), arg 1: 1 = also read the color image.
void BM_RenderFullFrame(benchmark::State& state) {
  const int width = static_cast<int>(state.range(0));
  Fixture f(width, width * 3 / 4);
  if (!f.renderer) return state.SkipWithError(f.error.c_str());
  testbed::hal::DepthFrame depth;
  testbed::hal::ColorFrame color;
  const bool with_color = state.range(1) != 0;
  const double cpu_start = ProcessCpuSeconds();
  for (auto _ : state) {
    if (!f.renderer->Render(f.sim->data(), &depth, with_color ? &color : nullptr, &f.error)) {
      return state.SkipWithError(f.error.c_str());
    }
    benchmark::DoNotOptimize(depth.depth_m.data());
  }
  SetCounters(state, cpu_start);
}
BENCHMARK(BM_RenderFullFrame)
    ->Args({640, 0})
    ->Args({640, 1})
    ->Args({320, 0})
    ->Args({320, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// A band of rows centred on the optical axis of the 640x480 image; arg: rows.
void BM_RenderDepthBand(benchmark::State& state) {
  Fixture f(640, 480);
  if (!f.renderer) return state.SkipWithError(f.error.c_str());
  const int rows = static_cast<int>(state.range(0));
  const int begin = 240 - rows / 2;
  testbed::hal::DepthFrame band;
  const double cpu_start = ProcessCpuSeconds();
  for (auto _ : state) {
    if (!f.renderer->RenderDepthBand(f.sim->data(), begin, begin + rows, &band, &f.error)) {
      return state.SkipWithError(f.error.c_str());
    }
    benchmark::DoNotOptimize(band.depth_m.data());
  }
  SetCounters(state, cpu_start);
}
BENCHMARK(BM_RenderDepthBand)
    ->Arg(1)
    ->Arg(20)
    ->Arg(60)
    ->Arg(120)
    ->Arg(240)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The full noise model on a rendered 640x480 frame (the copy of the clean frame is included).
void BM_DepthNoise(benchmark::State& state) {
  Fixture f(640, 480);
  if (!f.renderer) return state.SkipWithError(f.error.c_str());
  testbed::hal::DepthFrame clean;
  if (!f.renderer->Render(f.sim->data(), &clean, nullptr, &f.error)) {
    return state.SkipWithError(f.error.c_str());
  }
  testbed::sim::DepthNoise noise(testbed::sim::DepthNoiseOptions{});
  std::mt19937_64 rng(1);
  testbed::hal::DepthFrame noisy;
  const double cpu_start = ProcessCpuSeconds();
  for (auto _ : state) {
    noisy = clean;
    noise.Apply(&rng, &noisy);
    benchmark::DoNotOptimize(noisy.depth_m.data());
  }
  SetCounters(state, cpu_start);
}
BENCHMARK(BM_DepthNoise)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
