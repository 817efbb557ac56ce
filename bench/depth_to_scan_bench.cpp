// Cost of one depth -> scan conversion of a 640x480 frame (target: well under 1 ms), per mode and
// beam count, and in band mode with the Xtion's surface window (hal::DepthToScanOptions). The
// frame is a room-like synthetic scene: a wall at 3 m with a random per-pixel
// jitter and 5 % of pixels without measurement, so the branches are not all predicted.
#include <benchmark/benchmark.h>

#include <random>
#include <string>

#include "hal/depth_to_scan.hpp"

namespace {

using testbed::hal::CameraIntrinsics;
using testbed::hal::CameraMount;
using testbed::hal::DepthFrame;
using testbed::hal::DepthToScan;
using testbed::hal::DepthToScanOptions;
using testbed::hal::ScanMode;

DepthFrame RoomFrame(const CameraIntrinsics& k) {
  DepthFrame f;
  f.intrinsics = k;
  f.depth_m.resize(static_cast<size_t>(k.width) * k.height);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<float> jitter(-0.01f, 0.01f), coin(0.0f, 1.0f);
  for (float& z : f.depth_m) z = coin(rng) < 0.05f ? 0.0f : 3.0f + jitter(rng);
  return f;
}

void BM_DepthToScan(benchmark::State& state) {
  const CameraIntrinsics k{640, 480, 570.3, 570.3, 319.5, 239.5};
  DepthToScanOptions o;
  o.mode = state.range(0) == 0 ? ScanMode::kRow : ScanMode::kBand;
  o.beams = static_cast<int>(state.range(1));
  o.scan_height = 10;
  o.surface_window = state.range(2) ? 0.010 : 0.0;
  CameraMount mount;
  mount.pitch = 0.1;
  const DepthToScan conv(o, mount, k);
  const DepthFrame frame = RoomFrame(k);
  testbed::slam::LaserScan scan;
  std::string error;
  for (auto _ : state) {
    if (!conv.Convert(frame, &scan, &error)) state.SkipWithError(error.c_str());
    benchmark::DoNotOptimize(scan.ranges.data());
  }
  state.SetLabel(std::string(o.mode == ScanMode::kRow ? "row, 10 rows" : "band, every pixel") +
                 ", " + std::to_string(o.beams == 0 ? k.width : o.beams) + " beams" +
                 (o.surface_window > 0.0 ? ", surface window" : ""));
}
BENCHMARK(BM_DepthToScan)
    ->Args({0, 0, 0})
    ->Args({1, 0, 0})
    ->Args({1, 320, 0})
    ->Args({1, 59, 0})
    ->Args({1, 160, 0})
    ->Args({1, 160, 1})
    ->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
