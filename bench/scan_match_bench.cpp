// Time of one scan match (eq. (11): the heading sweep and the hill climb, 180 returns) and of one
// p(z | m, x) (eq. (13)-(15)) on a map of the synthetic room, with each of the matcher's kernels
// (slam::MatchKernel): kernel 0 the widest the CPU runs (two returns a look-up with AVX2), 1 the
// four-lane form. Both give the same results to the bit (scan_matcher_test.cpp); this measures
// what the wider one saves on the machine at hand.
#include <benchmark/benchmark.h>

#include <cmath>

#include "slam/prepared_scan.hpp"
#include "slam/scan_matcher.hpp"
#include "slam/synthetic_room.hpp"

namespace {

using testbed::slam::LikelihoodOptions;
using testbed::slam::MapOptions;
using testbed::slam::MatcherOptions;
using testbed::slam::MatchKernel;
using testbed::slam::MatchResult;
using testbed::slam::Pose2;
using testbed::slam::PreparedScan;
using testbed::slam::PrepareOptions;
using testbed::slam::PrepareScan;
using testbed::slam::ScanMatcher;
using testbed::slam::SyntheticRoom;
using testbed::slam::SyntheticRoomMap;
using testbed::slam::TiledGrid;

constexpr Pose2 kTruth{4.0, 4.0, 0.3};

struct RoomCase {
  TiledGrid grid;
  PreparedScan scan;
  RoomCase() : grid(SyntheticRoomMap(SyntheticRoom::Default(), kTruth, 0.05)) {
    PrepareOptions prep;
    prep.match_beams = 180;
    scan = PrepareScan(SyntheticRoom::Default().Scan(kTruth, 361, M_PI, 30.0, 0), prep);
  }
};

const RoomCase& Room() {
  static const RoomCase room;
  return room;
}

MatchKernel KernelOf(const benchmark::State& state) {
  return state.range(0) == 0 ? MatchKernel::kWidest : MatchKernel::kFourLane;
}

void BM_ScanMatch(benchmark::State& state) {
  const RoomCase& room = Room();
  const ScanMatcher matcher(MatcherOptions{}, MapOptions{}, LikelihoodOptions{}, KernelOf(state));
  const Pose2 start{kTruth.x + 0.12, kTruth.y - 0.08, kTruth.theta + 0.05};
  int evaluations = 0;
  for (auto _ : state) {
    const MatchResult m = matcher.Match(room.grid, start, room.scan.match_points, nullptr, 0.1);
    benchmark::DoNotOptimize(m);
    evaluations = m.evaluations;
  }
  state.counters["evaluations"] = evaluations;
}

void BM_LogLikelihood(benchmark::State& state) {
  const RoomCase& room = Room();
  const ScanMatcher matcher(MatcherOptions{}, MapOptions{}, LikelihoodOptions{}, KernelOf(state));
  for (auto _ : state) {
    benchmark::DoNotOptimize(matcher.LogLikelihood(room.grid, kTruth, room.scan.match_points));
  }
}

BENCHMARK(BM_ScanMatch)->ArgName("kernel")->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_LogLikelihood)->ArgName("kernel")->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
