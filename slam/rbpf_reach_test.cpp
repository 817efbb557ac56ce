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
// does not shorten. The last test runs with the draw the profile had before (Draw::kHalf): what it
// asserts holds only with that draw.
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

// Eq. (16)'s draw: the profile's (nearly at the fitted mean) or the one it had before (half the
// fitted spread, floors 0.002 rad and 5 mm), whose spread along the corridor let the pillars pull
// the path out where the profile's leaves it to the prior and the calibration.
enum class Draw { kProfile, kHalf };

// The estimate's error along the corridor at the end (m; < 0: short).
double AlongTrackError(std::uint64_t seed, FarReturns far, Draw draw = Draw::kProfile) {
  const SyntheticRoom corridor = PillarCorridor();
  RbpfOptions o;
  EXPECT_TRUE(RbpfProfile("depth-camera", &o));
  o.particles = 10;
  o.loop.enabled = false;
  o.update.linear = o.update.angular = 0.0;
  if (draw == Draw::kHalf) {
    o.proposal.sample_scale = 0.5;
    o.proposal.min_sigma_angular = 0.002;
    o.proposal.min_sigma_linear = 0.005;
  }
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
// mean of eight seeds: within 0.076 m. Measured with the profile's draw: seeds 1-8 -0.026 / -0.025
// / -0.024 / -0.026 / -0.031 / -0.021 / -0.027 / -0.027 m (mean -0.026; with the half draw before
// it, +0.006 to -0.064, mean -0.021); the rule on the live map (match_reach_history false) gave
// -0.221 / -0.220 / -0.203 / -0.213 / -0.217 / -0.202 / -0.221 / -0.199 m (mean -0.212, shorter
// than the odometry; -0.181 with the half draw).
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
// match.along_weight 0): on every seed less short than on the live map alone. Measured with the
// profile's draw: seeds 1-8 -0.160 / -0.158 / -0.168 / -0.166 / -0.166 / -0.161 / -0.168 / -0.158 m
// (mean -0.163), each 0.035-0.063 m above the live map's figure above.
TEST(RbpfReach, FarReturnsAcrossTheirWallAreLessShortThanOnTheLiveMap) {
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    SCOPED_TRACE(seed);
    EXPECT_GT(AlongTrackError(seed, FarReturns::kAcrossTheWall),
              AlongTrackError(seed, FarReturns::kLiveMap));
  }
}

// With the half draw they also end less short than the odometry on the mean (they add no pull of
// their own). Measured: seeds 1-8 -0.101 / -0.115 / -0.094 / -0.123 / -0.139 / -0.105 / -0.142 /
// -0.124 m (mean -0.118), each 0.053-0.074 m above the live map's figure with that draw. With the
// profile's draw this does not hold: mean -0.163 m, 1.1 cm beyond the odometry (above;
// docs/ROBUSTNESS.md, the proposal's draw nearly at its mean).
TEST(RbpfReach, WithTheHalfDrawFarReturnsAcrossTheirWallAddNoPull) {
  double sum = 0.0;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    SCOPED_TRACE(seed);
    const double across = AlongTrackError(seed, FarReturns::kAcrossTheWall, Draw::kHalf);
    EXPECT_GT(across, AlongTrackError(seed, FarReturns::kLiveMap, Draw::kHalf));
    sum += across;
  }
  EXPECT_GT(sum / 8.0, -0.152);
}

}  // namespace
}  // namespace testbed::slam
