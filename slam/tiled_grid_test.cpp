#include "slam/tiled_grid.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <thread>
#include <vector>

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

namespace testbed::slam {
namespace {

// Copies of one grid, each read and then written by its own thread (as the filter's particles
// after a resampling): every copy gets its own values, the original keeps its own, and under
// ThreadSanitizer the copy-on-write protocol (TileRef's acquire/release count) must raise no
// report.
TEST(TiledGrid, ConcurrentCopyOnWriteOfSharedTiles) {
  constexpr int kCopies = 4, kSide = 3 * kTileSize, kRounds = 3;
  TiledGrid base(0.05);
  for (int y = 0; y < kSide; ++y) {
    for (int x = 0; x < kSide; ++x) base.AddLogOdds(x, y, 0.5, 5.0);
  }
  std::vector<TiledGrid> grids(kCopies, base);
  for (int round = 0; round < kRounds; ++round) {
    std::vector<double> sums(kCopies, 0.0);
    std::vector<std::thread> threads;
    for (int k = 0; k < kCopies; ++k) {
      threads.emplace_back([&, k] {
        TiledGrid& g = grids[static_cast<std::size_t>(k)];
        for (int y = 0; y < kSide; ++y) {
          for (int x = 0; x < kSide; ++x) sums[static_cast<std::size_t>(k)] += g.Get(x, y);
        }
        // Grid k writes row k of every tile row: the last grid to write a tile finds itself its
        // only holder (from round 1 on) and writes it in place, after the others read it.
        for (int ty = 0; ty < 3; ++ty) {
          for (int x = 0; x < kSide; ++x) g.AddLogOdds(x, ty * kTileSize + k, -0.4, 5.0);
        }
      });
    }
    for (std::thread& t : threads) t.join();
    for (int k = 1; k < kCopies; ++k) EXPECT_EQ(sums[static_cast<std::size_t>(k)], sums[0]);
    // Resample: every grid becomes a copy of grid `round` (tiles shared again between threads).
    const TiledGrid parent = grids[static_cast<std::size_t>(round)];
    for (TiledGrid& g : grids) g = parent;
  }
  // The original was never written through its copies.
  for (int y = 0; y < kSide; ++y) {
    for (int x = 0; x < kSide; ++x) ASSERT_FLOAT_EQ(base.Get(x, y), Q(0.5));
  }
  // Round r's parent is grid r, which inherited rows 0..r-1 (one write each) and wrote row r:
  // in the end rows 0..kRounds-1 of every tile row hold one write, the others none.
  for (const TiledGrid& g : grids) {
    for (int y = 0; y < kSide; ++y) {
      const float expected = (y & kTileMask) < kRounds ? Q(0.5) + Q(-0.4) : Q(0.5);
      for (int x = 0; x < kSide; ++x) ASSERT_FLOAT_EQ(g.Get(x, y), expected) << x << ", " << y;
    }
  }
}

}  // namespace
}  // namespace testbed::slam
