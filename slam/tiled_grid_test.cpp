#include "slam/tiled_grid.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace testbed::slam {
namespace {

// What the grid stores for a log-odds value (fixed point).
float Q(double l) { return QuantiseLogOdds(l) / kLogOddsScale; }

TEST(TiledGrid, TileOfIsFloorDivision) {
  const int n = kTileSize;
  EXPECT_EQ(TileOf(0), 0);
  EXPECT_EQ(TileOf(n - 1), 0);
  EXPECT_EQ(TileOf(n), 1);
  EXPECT_EQ(TileOf(-1), -1);
  EXPECT_EQ(TileOf(-n), -1);
  EXPECT_EQ(TileOf(-n - 1), -2);
}

TEST(TiledGrid, UnobservedIsNanAndWritesGrowInEveryDirection) {
  TiledGrid g(0.05);
  EXPECT_TRUE(std::isnan(g.Get(5, 5)));
  g.AddLogOdds(5, 5, 0.5, 5.0);
  g.AddLogOdds(-1000, 3, -0.4, 5.0);
  g.AddLogOdds(2000, -700, 0.85, 5.0);
  g.AddLogOdds(-5, 4000, 0.85, 5.0);
  EXPECT_FLOAT_EQ(g.Get(5, 5), 0.5f);
  EXPECT_FLOAT_EQ(g.Get(-1000, 3), Q(-0.4));
  EXPECT_FLOAT_EQ(g.Get(2000, -700), Q(0.85));
  EXPECT_FLOAT_EQ(g.Get(-5, 4000), Q(0.85));
  EXPECT_TRUE(std::isnan(g.Get(6, 5)));
  EXPECT_EQ(g.AllocatedTiles(), 4);
  int x0, y0, x1, y1;
  ASSERT_TRUE(g.AllocatedCellBounds(&x0, &y0, &x1, &y1));
  EXPECT_EQ(x0, TileOf(-1000) * kTileSize);
  EXPECT_EQ(y1, (TileOf(4000) + 1) * kTileSize);
}

TEST(TiledGrid, ClampBoundsTheLogOdds) {
  TiledGrid g(0.05);
  for (int k = 0; k < 20; ++k) g.AddLogOdds(0, 0, 0.85, 5.0);
  for (int k = 0; k < 30; ++k) g.AddLogOdds(1, 0, -0.4, 5.0);
  EXPECT_FLOAT_EQ(g.Get(0, 0), 5.0f);
  EXPECT_FLOAT_EQ(g.Get(1, 0), -5.0f);
}

// A copy shares every tile; a write to the copy unshares only the tile written, and the original
// keeps its value.
TEST(TiledGrid, CopyOnWriteLeavesTheSiblingUntouched) {
  TiledGrid a(0.05);
  a.AddLogOdds(0, 0, 0.85, 5.0);
  a.AddLogOdds(100, 0, 0.85, 5.0);
  TiledGrid b = a;
  EXPECT_TRUE(b.SharesTileWith(a, 0, 0));
  EXPECT_TRUE(b.SharesTileWith(a, TileOf(100), 0));
  b.AddLogOdds(1, 1, -0.4, 5.0);
  b.AddLogOdds(0, 0, -0.4, 5.0);
  EXPECT_FALSE(b.SharesTileWith(a, 0, 0));
  EXPECT_TRUE(b.SharesTileWith(a, TileOf(100), 0));
  EXPECT_FLOAT_EQ(a.Get(0, 0), Q(0.85));
  EXPECT_TRUE(std::isnan(a.Get(1, 1)));
  EXPECT_FLOAT_EQ(b.Get(0, 0), Q(0.85) + Q(-0.4));
  EXPECT_FLOAT_EQ(b.Get(1, 1), Q(-0.4));
  // And the other way round: writing to the original does not reach the copy.
  a.AddLogOdds(100, 0, 0.85, 5.0);
  EXPECT_FLOAT_EQ(b.Get(100, 0), Q(0.85));
  EXPECT_FLOAT_EQ(a.Get(100, 0), 2 * Q(0.85));
}

}  // namespace
}  // namespace testbed::slam

namespace testbed::slam {
namespace {

// The mean hit position: two returns at 0.2 and 0.6 of a cell average to 0.4 (within 1/256).
TEST(TiledGrid, HitMeanAveragesTheReturns) {
  GridTile t;
  AddHit(t, 5, 0.2, 0.9);
  AddHit(t, 5, 0.6, 0.1);
  EXPECT_NEAR(t.cells[5].hit_x / 256.0, 0.4, 1.0 / 256);
  EXPECT_NEAR(t.cells[5].hit_y / 256.0, 0.5, 1.0 / 256);
  EXPECT_EQ(t.hits[5], 2);
}

}  // namespace
}  // namespace testbed::slam
