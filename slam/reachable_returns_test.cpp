// KeepReachableReturns on a hand-checked map: 0.1 m cells, one scan from the origin facing +x
// with returns 2 m away at 0, 0.1 and 0.2 rad mapped; the next scan's returns are judged against
// a 1.5 m reach.
#include "slam/reachable_returns.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "slam/map_update.hpp"
#include "slam/scan_matcher.hpp"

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

// A view from the origin facing +x, beams from -0.5 to +0.5 rad, farthest return 3 m; margin 5 cm.
ScanView ViewAtOrigin() {
  ScanView v;
  v.angle_min = -0.5;
  v.angle_max = 0.5;
  v.reach = 3.0;
  return v;
}

// Inside: 2 m ahead. Past the reach less the margin: 2.96 m (2.95 is the limit). At 2 m the
// margin is asin(0.05 / 2) = 0.025 rad of bearing: 0.47 rad is inside, 0.49 rad is not.
TEST(Sees, InsideItsReachAndFieldOfViewByTheMargin) {
  const ScanView v = ViewAtOrigin();
  EXPECT_TRUE(Sees(v, 2.0, 0.0, 0.05));
  EXPECT_TRUE(Sees(v, 2.94, 0.0, 0.05));
  EXPECT_FALSE(Sees(v, 2.96, 0.0, 0.05));
  EXPECT_TRUE(Sees(v, 2.0 * std::cos(0.47), 2.0 * std::sin(0.47), 0.05));
  EXPECT_FALSE(Sees(v, 2.0 * std::cos(0.49), 2.0 * std::sin(0.49), 0.05));
  EXPECT_FALSE(Sees(v, 2.0 * std::cos(-0.49), 2.0 * std::sin(-0.49), 0.05));
  EXPECT_FALSE(Sees(v, -1.0, 0.0, 0.05));  // behind
}

// The sensor 0.1 m ahead of a base at (1, 1) facing +y: at (1, 1.1), facing +y; four beams from
// -0.1 rad every 0.1: the last at 0.2 rad; the farthest return 2 m.
TEST(ViewOf, IsTheSensorsPoseFieldOfViewAndFarthestReturn) {
  LaserScan scan = Fan({1.0f, 2.0f, kInf, 1.5f});
  scan.angle_min = -0.1;
  scan.sensor_pose = {0.1, 0.0, 0.0};
  const ScanView v = ViewOf(scan, {1.0, 1.0, M_PI / 2}, 30.0);
  EXPECT_NEAR(v.sensor.x, 1.0, 1e-12);
  EXPECT_NEAR(v.sensor.y, 1.1, 1e-12);
  EXPECT_NEAR(v.sensor.theta, M_PI / 2, 1e-12);
  EXPECT_NEAR(v.angle_min, -0.1, 1e-12);
  EXPECT_NEAR(v.angle_max, 0.2, 1e-12);
  EXPECT_DOUBLE_EQ(v.reach, 2.0);
}

// The return at 2 m, 0.1 rad, beyond the 1.5 m reach, lands on the mapped wall. With the edge of
// the range at 1.5 m too, the return lies in the band where the last scans' walls end. Seen by the
// scan that mapped it only at that scan's farthest return (2 m, not 1.9 m inside it): the end of
// what it reached, dropped. Seen by a view 0.5 m further back that reached 3 m: kept. On an old map
// that holds the wall (a place mapped before): kept, whatever the views; but not when the live map
// no longer holds it. Nearer than the edge (2.5 m), the live map decides alone.
TEST(KeepReachableReturns, BeyondTheReachOnlyWhereAViewSawItOrTheOldMapHoldsIt) {
  const TiledGrid wall = MappedWall();
  const TiledGrid empty(0.1);
  ScanView mapper = ViewAtOrigin();
  mapper.reach = 2.0;
  ScanView behind = ViewAtOrigin();
  behind.sensor = {-0.5, 0.0, 0.0};
  auto kept = [&](const TiledGrid* old_map, const TiledGrid& live,
                  const std::vector<ScanView>& views, float range = 2.0f, double edge = 1.5) {
    PreparedScan scan = Prepare(Fan({kInf, range}));
    KeepReachableReturns(old_map, live, views, 0.1, -2.5f, {0.0, 0.0, 0.0}, 1.5, edge, &scan);
    EXPECT_EQ(scan.likelihood_points.size(), scan.match_points.size());
    return scan.match_points.size();
  };
  EXPECT_EQ(kept(nullptr, wall, {mapper}), 0u);
  EXPECT_EQ(kept(nullptr, wall, {mapper, behind}), 1u);
  EXPECT_EQ(kept(&empty, wall, {mapper}), 0u);
  EXPECT_EQ(kept(&wall, wall, {}), 1u);
  EXPECT_EQ(kept(&wall, empty, {mapper, behind}), 0u);
  EXPECT_EQ(kept(&empty, wall, {mapper}, 2.0f, 2.5), 1u);
  EXPECT_EQ(kept(&empty, empty, {mapper}, 2.0f, 2.5), 0u);
  // The live map's wall at 2.11 m, the old map's at 2 m: the return (cell (20, 2)) lies 1.1 cells
  // from the old mean hit (cell (19, 1)), more than the live test's one cell, within the old map's
  // 3 x 3 window (the particle it came from mapped the wall a little elsewhere): kept.
  TiledGrid moved(0.1);
  IntegrateScan(moved, {0.0, 0.0, 0.0}, Prepare(Fan({2.11f, 2.11f, 2.11f})), {0.85, -0.4, 5.0});
  EXPECT_EQ(kept(&wall, moved, {}, 2.11f), 1u);
  EXPECT_GT(NearestObstacleDistance2(wall, 2.11 * std::cos(0.1), 2.11 * std::sin(0.1), -2.5f),
            1.0f);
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
