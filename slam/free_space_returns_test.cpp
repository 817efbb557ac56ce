// SetAsideFreeSpaceReturns on a hand-made grid of 0.1 m cells: along y = 0.05 m, cells 5-19 were
// crossed by six beams (l = 6 x -0.4 = -2.4) and cell 20 is a wall; cell 30 was crossed twice.
#include "slam/free_space_returns.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "slam/map_update.hpp"
#include "slam/scan_matcher.hpp"

namespace testbed::slam {
namespace {

constexpr double kCell = 0.1;
const int kObstacleQ = QuantiseLogOdds(-2.5);  // MapOptions::occupied_log_odds
const int kFreeQ = QuantiseLogOdds(-2.0);

TiledGrid Corridor() {
  TiledGrid grid(kCell);
  for (int k = 0; k < 6; ++k) {
    for (int cx = 5; cx < 20; ++cx) grid.AddLogOdds(cx, 0, -0.4, 5.0);
    grid.AddLogOdds(30, 0, k < 2 ? -0.4 : 0.0, 5.0);
  }
  grid.AddReturn(20, 0, 0.85, 5.0);
  return grid;
}

// Returns straight ahead of a base at the origin facing +x, at the given ranges.
PreparedScan Ahead(const std::vector<double>& ranges) {
  PreparedScan scan;
  for (double r : ranges) {
    scan.match_points.push_back({r, 0.05, 1.0, 0.0});
    scan.likelihood_points.push_back({r, 0.05, 1.0, 0.0});
    scan.map_beams.push_back({{r, 0.05}, true});
  }
  return scan;
}

TEST(FreeSpaceReturns, OnlyReturnsInSurelyFreeCellsAwayFromWallsAreSetAside) {
  const TiledGrid grid = Corridor();
  // 1.05 m: cell 10, free at -2.4, no wall within a cell. 1.75 and 1.85 m: cells 17 and 18, three
  // and two cells from the wall's hit at 2.05 m, still outside the window. 1.95 m: cell 19, next
  // to the wall (its window holds it). 2.05 m: the wall. 3.05 m: cell 30, crossed only twice
  // (-0.8). 4.05 m: never seen.
  EXPECT_TRUE(InSeenFreeSpace(grid, kObstacleQ, kFreeQ, 1.05, 0.05));
  EXPECT_TRUE(InSeenFreeSpace(grid, kObstacleQ, kFreeQ, 1.75, 0.05));
  EXPECT_TRUE(InSeenFreeSpace(grid, kObstacleQ, kFreeQ, 1.85, 0.05));
  EXPECT_FALSE(InSeenFreeSpace(grid, kObstacleQ, kFreeQ, 1.95, 0.05));
  EXPECT_FALSE(InSeenFreeSpace(grid, kObstacleQ, kFreeQ, 2.05, 0.05));
  EXPECT_FALSE(InSeenFreeSpace(grid, kObstacleQ, kFreeQ, 3.05, 0.05));
  EXPECT_FALSE(InSeenFreeSpace(grid, kObstacleQ, kFreeQ, 4.05, 0.05));

  PreparedScan scan = Ahead({1.05, 1.95, 2.05, 3.05, 4.05});
  EXPECT_EQ(SetAsideFreeSpaceReturns(grid, kObstacleQ, kFreeQ, {0.0, 0.0, 0.0}, &scan), 1);
  ASSERT_EQ(scan.match_points.size(), 4u);
  EXPECT_EQ(scan.likelihood_points.size(), 4u);
  EXPECT_DOUBLE_EQ(scan.match_points[0].x, 1.95);
  ASSERT_EQ(scan.map_beams.size(), 5u);  // the map still gets every beam
  EXPECT_TRUE(scan.map_beams[0].in_free_space);
  for (int k = 1; k < 5; ++k) EXPECT_FALSE(scan.map_beams[k].in_free_space) << k;

  // The same returns seen from a base 1 m further back: the pose decides, not the base frame.
  PreparedScan back = Ahead({2.05});
  EXPECT_EQ(SetAsideFreeSpaceReturns(grid, kObstacleQ, kFreeQ, {-1.0, 0.0, 0.0}, &back), 1);
  EXPECT_TRUE(back.match_points.empty());
}

// What stays becomes a wall: each update that sees the object raises its cell by log_odds_occupied
// (0.85) without marking it hit, so from -2.4 it leaves seen free space after one update (-1.55)
// while no matcher takes it for an obstacle; the next return is an ordinary hit, and an obstacle.
TEST(FreeSpaceReturns, AnObjectThatStaysIsMappedAfterItLeavesFreeSpace) {
  TiledGrid grid = Corridor();
  const LogOddsUpdate update{0.85, -0.4, 5.0};
  const Pose2 origin{0.0, 0.0, 0.0};
  // A beam ending at 1.05 m: integrate only its end (its free cells are cells 0-9, not tested).
  PreparedScan first = Ahead({1.05});
  ASSERT_EQ(SetAsideFreeSpaceReturns(grid, kObstacleQ, kFreeQ, origin, &first), 1);
  IntegrateScan(grid, origin, first, update);
  EXPECT_NEAR(grid.Get(10, 0), -2.4 + 0.85, 7 * 0.5 / 1024);  // seven rounded fixed-point updates
  EXPECT_GE(NearestObstacleDistance2(grid, 1.05, 0.05, -2.5), kNoMatch);  // not an obstacle
  PreparedScan second = Ahead({1.05});
  EXPECT_EQ(SetAsideFreeSpaceReturns(grid, kObstacleQ, kFreeQ, origin, &second), 0);
  IntegrateScan(grid, origin, second, update);
  EXPECT_LT(NearestObstacleDistance2(grid, 1.05, 0.05, -2.5), 1.0f);  // a wall now
}

}  // namespace
}  // namespace testbed::slam
