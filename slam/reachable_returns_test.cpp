// KeepReachableReturns on a hand-checked map: 0.1 m cells, one scan from the origin facing +x
// with returns 2 m away at 0, 0.1 and 0.2 rad mapped; the next scan's returns are judged against
// a 1.5 m reach.
#include "slam/reachable_returns.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "slam/map_update.hpp"

namespace testbed::slam {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

LaserScan Fan(std::vector<float> ranges) {
  LaserScan scan;
  scan.angle_min = 0.0;
  scan.angle_increment = 0.1;
  scan.range_min = 0.1;
  scan.range_max = 10.0;
  scan.ranges = std::move(ranges);
  return scan;
}

PreparedScan Prepare(const LaserScan& scan) {
  PrepareOptions o;
  o.max_usable_range = 10.0;
  o.match_beams = 0;
  o.likelihood_beams = 0;
  return PrepareScan(scan, o);
}

TiledGrid MappedWall() {
  TiledGrid grid(0.1);
  IntegrateScan(grid, {0.0, 0.0, 0.0}, Prepare(Fan({2.0f, 2.0f, 2.0f})), {0.85, -0.4, 5.0});
  return grid;
}

std::vector<double> Ranges(const std::vector<MatchPoint>& points) {
  std::vector<double> r;
  for (const MatchPoint& p : points) r.push_back(std::hypot(p.x, p.y));
  return r;
}

// 1 m at 0 rad: within reach. 2 m at 0.1 rad: beyond, on a mapped return. 2 m at 0.3 rad: beyond,
// 2 cells from the nearest mapped return (at 0.2 rad, 0.2 m away). Only the last is dropped, from
// matching and weighing alike; the map beams stay.
TEST(KeepReachableReturns, KeepsWhatTheLastScanReachedOrTheMapHolds) {
  const TiledGrid grid = MappedWall();
  PreparedScan scan = Prepare(Fan({1.0f, 2.0f, kInf, 2.0f}));
  ASSERT_EQ(scan.match_points.size(), 3u);
  const std::size_t beams = scan.map_beams.size();
  KeepReachableReturns(grid, -2.5f, {0.0, 0.0, 0.0}, 1.5, &scan);
  ASSERT_EQ(scan.match_points.size(), 2u);
  EXPECT_NEAR(Ranges(scan.match_points)[0], 1.0, 1e-6);
  EXPECT_NEAR(Ranges(scan.match_points)[1], 2.0, 1e-6);
  EXPECT_EQ(scan.likelihood_points.size(), 2u);
  EXPECT_EQ(scan.map_beams.size(), beams);
}

// Straight ahead: 2.04 m lands 0.4 cells past the mapped return at 2 m (kept); 2.15 m lands 1.5
// cells past it (dropped: more than one cell).
TEST(KeepReachableReturns, OneCellOfTheMappedReturn) {
  const TiledGrid grid = MappedWall();
  PreparedScan near = Prepare(Fan({2.04f}));
  KeepReachableReturns(grid, -2.5f, {0.0, 0.0, 0.0}, 1.5, &near);
  EXPECT_EQ(near.match_points.size(), 1u);
  PreparedScan past = Prepare(Fan({2.15f}));
  KeepReachableReturns(grid, -2.5f, {0.0, 0.0, 0.0}, 1.5, &past);
  EXPECT_TRUE(past.match_points.empty());
}

// The map is looked up at the reference pose: 0.5 m to the left the same return lands on no
// mapped wall.
TEST(KeepReachableReturns, JudgesAtTheReferencePose) {
  const TiledGrid grid = MappedWall();
  PreparedScan scan = Prepare(Fan({2.0f}));
  KeepReachableReturns(grid, -2.5f, {0.0, 0.5, 0.0}, 1.5, &scan);
  EXPECT_TRUE(scan.match_points.empty());
}

// The farthest finite return within the usable range and range_max: a no-return (NaN), a
// beyond-range (+inf) and a return under range_min do not count; none left gives 0.
TEST(FarthestReturn, IsTheFarthestFiniteReturnWithinBothLimits) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  EXPECT_DOUBLE_EQ(FarthestReturn(Fan({1.0f, 3.5f, kInf, nan, 2.0f}), 30.0), 3.5);
  EXPECT_DOUBLE_EQ(FarthestReturn(Fan({1.0f, 3.5f, 2.0f}), 3.0), 2.0);
  LaserScan declared = Fan({1.0f, 9.0f, 2.0f});
  declared.range_max = 4.0;  // 9 m lies beyond what the sensor declares
  EXPECT_DOUBLE_EQ(FarthestReturn(declared, 30.0), 2.0);
  EXPECT_DOUBLE_EQ(FarthestReturn(Fan({0.05f, kInf, nan}), 30.0), 0.0);
}

}  // namespace
}  // namespace testbed::slam
