#include "slam/map_update.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "slam/grid_render.hpp"
#include "slam/prepared_scan.hpp"

namespace testbed::slam {
namespace {

// One-metre cells, the robot in the middle of cell (0, 0) facing +x, beams straight ahead.
LaserScan OneBeam(float range, double range_max) {
  LaserScan scan;
  scan.angle_min = 0.0;
  scan.angle_increment = 0.01;
  scan.range_min = 0.1;
  scan.range_max = range_max;
  scan.ranges = {range};
  return scan;
}

constexpr double kOcc = 0.85, kFree = -0.4;
// What the grid stores for a log-odds value (fixed point).
float Q(double l) { return QuantiseLogOdds(l) / kLogOddsScale; }

TiledGrid Integrate(const LaserScan& scan, double max_usable_range) {
  PrepareOptions prep;
  prep.max_usable_range = max_usable_range;
  TiledGrid grid(1.0);
  IntegrateScan(grid, {0.5, 0.5, 0.0}, PrepareScan(scan, prep), {kOcc, kFree, 5.0});
  return grid;
}

TEST(MapUpdate, ReturnMarksFreeCellsThenTheOccupiedEnd) {
  // End point (3.5, 0.5): cells 0..2 free, cell 3 occupied, beyond unknown (eq. (26)).
  const TiledGrid g = Integrate(OneBeam(3.0f, 80.0), 30.0);
  EXPECT_FLOAT_EQ(g.Get(0, 0), Q(kFree));
  EXPECT_FLOAT_EQ(g.Get(1, 0), Q(kFree));
  EXPECT_FLOAT_EQ(g.Get(2, 0), Q(kFree));
  EXPECT_FLOAT_EQ(g.Get(3, 0), Q(kOcc));
  EXPECT_TRUE(std::isnan(g.Get(4, 0)));
  EXPECT_TRUE(std::isnan(g.Get(1, 1)));
  EXPECT_TRUE(std::isnan(g.Get(-1, 0)));
}

TEST(MapUpdate, NoReturnClearsFreeSpaceToTheUsableRangeWithoutAnObstacle) {
  // +inf, sensor max 2.2 m: free up to x = 2.7 (cells 0..2), no occupied cell anywhere.
  const TiledGrid g = Integrate(OneBeam(std::numeric_limits<float>::infinity(), 2.2), 30.0);
  EXPECT_FLOAT_EQ(g.Get(0, 0), Q(kFree));
  EXPECT_FLOAT_EQ(g.Get(1, 0), Q(kFree));
  EXPECT_FLOAT_EQ(g.Get(2, 0), Q(kFree));
  EXPECT_TRUE(std::isnan(g.Get(3, 0)));
  // Capped by max_usable_range when that is shorter than the sensor's range.
  const TiledGrid h = Integrate(OneBeam(std::numeric_limits<float>::infinity(), 80.0), 1.2);
  EXPECT_FLOAT_EQ(h.Get(1, 0), Q(kFree));
  EXPECT_TRUE(std::isnan(h.Get(2, 0)));
}

TEST(MapUpdate, NoReturnRangeShortensOnlyTheNoReturnClearing) {
  PrepareOptions prep;
  prep.max_usable_range = 30.0;
  prep.no_return_range = 1.2;
  const float inf = std::numeric_limits<float>::infinity();
  // A no-return clears to x = 0.5 + 1.2 = 1.7: cells 0 and 1.
  TiledGrid g(1.0);
  IntegrateScan(g, {0.5, 0.5, 0.0}, PrepareScan(OneBeam(inf, 80.0), prep), {kOcc, kFree, 5.0});
  EXPECT_FLOAT_EQ(g.Get(1, 0), Q(kFree));
  EXPECT_TRUE(std::isnan(g.Get(2, 0)));
  // A sensor reporting its maximum (80 m) instead of +inf is a no-return as well.
  TiledGrid m(1.0);
  IntegrateScan(m, {0.5, 0.5, 0.0}, PrepareScan(OneBeam(80.0f, 80.0), prep), {kOcc, kFree, 5.0});
  EXPECT_TRUE(std::isnan(m.Get(2, 0)));
  // A return is not affected: free up to its end at x = 3.5, occupied there.
  TiledGrid h(1.0);
  IntegrateScan(h, {0.5, 0.5, 0.0}, PrepareScan(OneBeam(3.0f, 80.0), prep), {kOcc, kFree, 5.0});
  EXPECT_FLOAT_EQ(h.Get(2, 0), Q(kFree));
  EXPECT_FLOAT_EQ(h.Get(3, 0), Q(kOcc));
}

TEST(MapUpdate, ReturnBeyondTheUsableRangeIsClippedFreeOnly) {
  const TiledGrid g = Integrate(OneBeam(10.0f, 80.0), 2.2);
  EXPECT_FLOAT_EQ(g.Get(2, 0), Q(kFree));
  EXPECT_TRUE(std::isnan(g.Get(3, 0)));
  EXPECT_TRUE(std::isnan(g.Get(10, 0)));
}

TEST(MapUpdate, InvalidValuesAreIgnored) {
  for (float r : {std::numeric_limits<float>::quiet_NaN(), -std::numeric_limits<float>::infinity(),
                  0.05f /* below range_min */}) {
    const TiledGrid g = Integrate(OneBeam(r, 80.0), 30.0);
    EXPECT_EQ(g.AllocatedTiles(), 0) << r;
  }
}

TEST(MapUpdate, RepeatedScansAddUpAndRenderAsProbabilities) {
  PrepareOptions prep;
  TiledGrid grid(1.0);
  const PreparedScan s = PrepareScan(OneBeam(2.0f, 80.0), prep);
  IntegrateScan(grid, {0.5, 0.5, 0.0}, s, {kOcc, kFree, 5.0});
  IntegrateScan(grid, {0.5, 0.5, 0.0}, s, {kOcc, kFree, 5.0});
  EXPECT_FLOAT_EQ(grid.Get(1, 0), 2 * Q(kFree));
  EXPECT_FLOAT_EQ(grid.Get(2, 0), 2 * Q(kOcc));
  const ProbabilityGrid p = RenderProbabilityGrid(grid);
  EXPECT_EQ(p.width, 3);
  EXPECT_EQ(p.height, 1);
  EXPECT_DOUBLE_EQ(p.origin_x, 0.0);
  // eq. (23): p = 1 - 1 / (1 + exp(l)).
  EXPECT_NEAR(p.probability[2], 1.0 - 1.0 / (1.0 + std::exp(2.0 * Q(kOcc))), 1e-6);
  EXPECT_NEAR(p.probability[0], 1.0 - 1.0 / (1.0 + std::exp(2.0 * Q(kFree))), 1e-6);
}

}  // namespace
}  // namespace testbed::slam
