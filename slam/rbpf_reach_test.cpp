// The reach rule along a corridor (RbpfOptions::match.within_reach, slam/map_history.hpp): walls
// 2 m apart with a pillar on each side every 4 m (what fixes the position along the corridor), the
// depth camera's 58-degree, 4 m, 160-beam scan every 0.25 m for 15 m, the depth-camera profile,
// and wheels that read 1 % short (the realistic base of sim/error_presets.hpp): 0.15 m short at the
// end. The pillars let the scans correct that. A return just past the end of a wall the last scans
// mapped pulls the pose back onto it, and the path comes out short again. With
// match.reach_history, at the end of the sensor's range a return beyond the reach counts only on
// a wall the map held a max range of travel ago, or where a recent scan saw it well inside its
// range and field of view: no such return counts. With match.along_weight 0 (the profile's), such
// returns count by their distance across their wall only, which a pose moved back along the wall
// does not shorten.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "slam/rbpf.hpp"
#include "slam/rbpf_profiles.hpp"
#include "slam/synthetic_room.hpp"

namespace testbed::slam {
namespace {

constexpr int kSteps = 60;
constexpr double kStep = 0.2537;  // m: not a multiple of the 5 cm cells

// How the far returns are judged: on the live map by their whole distance, on the map history
// by their whole distance, or on the live map across their wall (the profile's default).
enum class FarReturns { kLiveMap, kReachHistory, kAcrossTheWall };

// The estimate's error along the corridor at the end (m; < 0: short).
double AlongTrackError(std::uint64_t seed, FarReturns far) {
  const SyntheticRoom corridor = PillarCorridor();
  RbpfOptions o;
  EXPECT_TRUE(RbpfProfile("depth-camera", &o));
  o.particles = 10;
  o.loop.enabled = false;
  o.update.linear = o.update.angular = 0.0;
  // The draw these figures were measured with (eq. (16) at half the fitted spread, floors 0.002
  // rad and 5 mm): its spread along the corridor is what lets the pillars pull the path out. With
  // the profile's near-deterministic draw (a tenth, 0.0002 rad, 1 mm) the pull is the prior's
  // and the calibration's alone: across the wall -0.158 to -0.168 m, on the live map -0.199 to
  // -0.221 m, with the map history -0.021 to -0.031 m (seeds 1-8), so across the wall it ends
  // 0.6-1.6 cm shorter than the odometry here; on the simulated corridor, with the scale learnt,
  // its along-track error is -0.07 to -0.20 % (docs/ROBUSTNESS.md, the proposal's draw).
  o.proposal.sample_scale = 0.5;
  o.proposal.min_sigma_angular = 0.002;
  o.proposal.min_sigma_linear = 0.005;
  o.match.reach_history = far == FarReturns::kReachHistory;
  // The profile scores the far returns across their wall; the other two, by their whole distance.
  if (far != FarReturns::kAcrossTheWall) o.match.along_weight = 1.0;
  RbpfSlam slam(o, seed, 1);
  for (int k = 0; k <= kSteps; ++k) {
    const Pose2 truth{k * kStep, 0.0, 0.0};
    const std::int64_t stamp = k * 100'000'000LL;
    const LaserScan scan = corridor.Scan(truth, 160, 58.0 * M_PI / 180.0, 4.0, stamp);
    EXPECT_TRUE(slam.AddScan(scan, {stamp, {0.99 * truth.x, 0.0, 0.0}}));
  }
  return slam.Estimate().x - kSteps * kStep;
}

// The odometry ends 0.152 m short. The filter is asked to remove at least half of that, on the
// mean of eight seeds: within 0.076 m. Measured: seeds 1-8 +0.006 / -0.022 / +0.019 / -0.037 /
// -0.064 / +0.016 / -0.053 / -0.034 m (mean -0.021); the rule on the live map
// (match_reach_history false) gave -0.165 / -0.185 / -0.138 / -0.183 / -0.218 / -0.156 / -0.214 /
// -0.197 m (mean -0.182, shorter than the odometry).
TEST(RbpfReach, ACorridorDoesNotComeOutShort) {
  double sum = 0.0;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    sum += AlongTrackError(seed, FarReturns::kReachHistory);
  }
  EXPECT_NEAR(sum / 8.0, 0.0, 0.076);
}

// The same on the live map alone, by their whole distance: shorter than the odometry (0.152 m
// short), as measured above.
TEST(RbpfReach, OnTheLiveMapAloneTheCorridorComesOutShort) {
  double sum = 0.0;
  for (std::uint64_t seed = 1; seed <= 8; ++seed)
    sum += AlongTrackError(seed, FarReturns::kLiveMap);
  EXPECT_LT(sum / 8.0, -0.152);
}

// The far returns at the end of the range scored across their wall only (the profile's default,
// match.along_weight 0): on every seed less short than on the live map alone, and on the mean less
// short than the odometry (it adds no pull of its own). Measured: seeds 1-8 -0.096 / -0.105 /
// -0.076 / -0.114 / -0.159 / -0.092 / -0.136 / -0.106 m (mean -0.111, standard deviation 0.026: the
// odometry's -0.152 m is 4.5 standard errors of the mean away), each 0.03-0.06 m above the live
// map's figure above.
TEST(RbpfReach, FarReturnsAcrossTheirWallDoNotPullTheCorridorShort) {
  double sum = 0.0;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    SCOPED_TRACE(seed);
    const double across = AlongTrackError(seed, FarReturns::kAcrossTheWall);
    EXPECT_GT(across, AlongTrackError(seed, FarReturns::kLiveMap));
    sum += across;
  }
  EXPECT_GT(sum / 8.0, -0.152);
}

}  // namespace
}  // namespace testbed::slam
