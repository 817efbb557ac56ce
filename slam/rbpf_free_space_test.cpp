// A person walking in front of the robot on the synthetic room (RbpfOptions::match
// .free_space_log_odds, slam/free_space_returns.hpp): for 15 scans, 21 beams around straight ahead
// (21 degrees, about 0.3 m wide at 0.8 m) return from a body 0.8 m ahead, in space the scans before
// crossed many times. With the rule those returns are set aside; without it they are matched, and
// once hit the body's cells are obstacles to the matcher.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "slam/rbpf.hpp"
#include "slam/synthetic_room.hpp"

namespace testbed::slam {
namespace {

constexpr int kFirst = 30, kLast = 44;  // the scans with the person in them
constexpr int kPersonBeams = 21;        // centred on beam 90 of 181 (straight ahead)

struct Outcome {
  int set_aside_min = 0;  // over the person's updates, the fewest returns set aside
  int set_aside_max = 0;  // over the other updates, the most
  double error_m = 0.0;   // position error of the estimate at the last scan
};

Outcome MapWithPerson(double free_space_log_odds) {
  const SyntheticRun run = MakeSyntheticRun(60, 21);
  RbpfOptions o;
  o.particles = 10;
  o.match.free_space_log_odds = free_space_log_odds;
  o.update.linear = o.update.angular = 0.0;
  RbpfSlam slam(o, 5, 1);
  Outcome out;
  out.set_aside_min = kPersonBeams;
  for (int k = 0; k < static_cast<int>(run.scans.size()); ++k) {
    LaserScan scan = run.scans[k];
    const bool person = k >= kFirst && k <= kLast;
    if (person) {
      for (int b = 90 - kPersonBeams / 2; b <= 90 + kPersonBeams / 2; ++b) {
        scan.ranges[static_cast<std::size_t>(b)] = 0.8f;
      }
    }
    if (!slam.AddScan(scan, run.odometry[k]) || k == 0) continue;
    const int n = slam.LastUpdate().free_space_returns;
    if (person) out.set_aside_min = std::min(out.set_aside_min, n);
    if (!person) out.set_aside_max = std::max(out.set_aside_max, n);
  }
  const Pose2 e = slam.Estimate();
  const Pose2& t = run.truth.back();
  out.error_m = std::hypot(e.x - t.x, e.y - t.y);
  return out;
}

TEST(RbpfFreeSpace, APersonInSeenSpaceIsSetAside) {
  const Outcome with = MapWithPerson(-2.0);
  const Outcome without = MapWithPerson(0.0);
  // Every update with the person sets all of its returns aside. Of the room's own exact returns
  // at most 2 of 180 are (one update: a box's corner seen anew, in a cell that beams to the wall
  // behind it had crossed).
  EXPECT_EQ(with.set_aside_min, kPersonBeams);
  EXPECT_LE(with.set_aside_max, 2);
  EXPECT_EQ(without.set_aside_min, 0);
  // Exact scans in a room no pose confuses: within two cells (5 cm) either way.
  EXPECT_LT(with.error_m, 0.1);
  EXPECT_LT(without.error_m, 0.1);
}

}  // namespace
}  // namespace testbed::slam
