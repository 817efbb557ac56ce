// MapHistory on hand-made grids: which map At() gives after which travel, and that a map kept is
// the map as it was (later writes to the live map do not reach it).
#include "slam/map_history.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace testbed::slam {
namespace {

TiledGrid WithReturnAt(int cx) {
  TiledGrid grid(0.1);
  grid.AddReturn(cx, 0, 0.85, 5.0);
  return grid;
}

bool HasReturnAt(const TiledGrid& grid, int cx) { return !std::isnan(grid.Get(cx, 0)); }

// Lag 1 m, spacing 0.25 m: maps at 0, 0.3, 0.6 (0.5 is 0.2 after 0.3: not kept), 1.2 m of travel.
TEST(MapHistory, GivesTheNewestMapALagOld) {
  MapHistory history(1.0, 0.25);
  EXPECT_EQ(history.At(0.0), nullptr);
  history.Add(0.0, WithReturnAt(0));
  history.Add(0.3, WithReturnAt(3));
  history.Add(0.5, WithReturnAt(5));
  history.Add(0.6, WithReturnAt(6));
  EXPECT_EQ(history.size(), 3);
  EXPECT_EQ(history.At(0.9), nullptr);  // the oldest is 0.9 old
  const TiledGrid* at_1_0 = history.At(1.0);
  ASSERT_NE(at_1_0, nullptr);
  EXPECT_TRUE(HasReturnAt(*at_1_0, 0));
  const TiledGrid* at_1_4 = history.At(1.4);  // 0.3 is 1.1 old, 0.6 only 0.8
  ASSERT_NE(at_1_4, nullptr);
  EXPECT_TRUE(HasReturnAt(*at_1_4, 3));
  EXPECT_EQ(history.size(), 2);  // the map of 0 m is dropped: 0.3 m's will do from now on
  history.Add(1.2, WithReturnAt(12));
  const TiledGrid* at_5 = history.At(5.0);
  ASSERT_NE(at_5, nullptr);
  EXPECT_TRUE(HasReturnAt(*at_5, 12));
  EXPECT_EQ(history.size(), 1);
  history.Clear();
  EXPECT_EQ(history.At(5.0), nullptr);
}

TEST(MapHistory, KeepsTheMapAsItWas) {
  MapHistory history(1.0, 0.25);
  TiledGrid live = WithReturnAt(0);
  history.Add(0.0, live);
  live.AddReturn(1, 0, 0.85, 5.0);  // same tile: copied on write, the history's copy unchanged
  const TiledGrid* old = history.At(1.0);
  ASSERT_NE(old, nullptr);
  EXPECT_TRUE(HasReturnAt(*old, 0));
  EXPECT_FALSE(HasReturnAt(*old, 1));
  EXPECT_TRUE(HasReturnAt(live, 1));
}

}  // namespace
}  // namespace testbed::slam
