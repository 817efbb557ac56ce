#include "slam/window_nearest.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <random>

namespace testbed::slam {
namespace {

constexpr int kThreshold = 0;  // log-odds above 0 (fixed point) is an obstacle

// A window of unknown cells, rows of four (the fourth is what the vector form loads and ignores).
struct Window {
  GridCell cells[3][4];
  WindowRows Rows() const { return {{cells[0], cells[1], cells[2]}}; }
  // Cell (i, j), i and j in -1..1, an obstacle with its mean hit at (hx, hy) / 256 of the cell.
  void Obstacle(int i, int j, std::uint8_t hx, std::uint8_t hy) {
    cells[j + 1][i + 1] = GridCell{1024, hx, hy};
  }
};

// Hand-checked: the end point at the centre cell's middle; one obstacle in the cell to its right
// with its hit at that cell's middle (1 cell away), one diagonal with its hit at its near corner.
TEST(WindowNearest, IsTheSquaredDistanceToTheNearestObstacleHit) {
  Window w;
  EXPECT_EQ(WindowNearest<false>(w.Rows(), 0.5f, 0.5f, kThreshold), kNoMatch);
  w.Obstacle(1, 0, 128, 128);
  EXPECT_FLOAT_EQ(WindowNearest<false>(w.Rows(), 0.5f, 0.5f, kThreshold), 1.0f);
  w.Obstacle(-1, -1, 255, 255);  // hit at (-1/256, -1/256) from the centre cell's corner
  const float d = 0.5f + 1.0f / 256.0f;
  EXPECT_FLOAT_EQ(WindowNearest<false>(w.Rows(), 0.5f, 0.5f, kThreshold), 2.0f * d * d);
  // Below the threshold, or in the ignored fourth column, a cell does not count.
  Window v;
  v.cells[1][3] = GridCell{1024, 0, 128};
  v.cells[1][2] = GridCell{-100, 128, 128};
  EXPECT_EQ(WindowNearest<false>(v.Rows(), 0.5f, 0.5f, kThreshold), kNoMatch);
}

// Along a surface whose normal is x: a hit straight above (1 cell along it) counts `along` of
// its squared distance.
TEST(WindowNearest, WeighsTheDistanceAlongTheSurface) {
  Window w;
  w.Obstacle(0, 1, 128, 128);
  const Across across{1.0f, 0.0f, 0.25f};
  EXPECT_FLOAT_EQ(WindowNearest<true>(w.Rows(), 0.5f, 0.5f, kThreshold, across), 0.25f);
  EXPECT_FLOAT_EQ(WindowNearest<false>(w.Rows(), 0.5f, 0.5f, kThreshold), 1.0f);
}

#if defined(__SSE2__)
// A window of random cells: a quarter unknown, the rest log-odds in [-40, 40] (fixed point, the
// threshold 0 among them) with random hit positions; every cell, the ignored fourth column too.
Window RandomWindow(std::mt19937& rng) {
  std::uniform_int_distribution<int> log_odds(-40, 40), byte(0, 255), kind(0, 3);
  Window w;
  for (auto& row : w.cells) {
    for (GridCell& c : row) {
      const int k = kind(rng);
      const std::int16_t q = k == 0 ? kUnknownQ : static_cast<std::int16_t>(log_odds(rng));
      c = GridCell{q, static_cast<std::uint8_t>(byte(rng)), static_cast<std::uint8_t>(byte(rng))};
    }
  }
  return w;
}

// The vector form is the scalar one to the bit, on random windows, end points, normals and
// weights (obstacles, free cells, unknown cells and log-odds at the threshold among them).
TEST(WindowNearest, VectorFormIsTheScalarFormToTheBit) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f), angle(-3.2f, 3.2f);
  int matched = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const Window w = RandomWindow(rng);
    const float fu = unit(rng), fv = unit(rng), a = angle(rng);
    const Across across{std::cos(a), std::sin(a), unit(rng)};
    const float s0 = WindowNearestScalar<false>(w.Rows(), fu, fv, kThreshold);
    const float v0 = WindowNearestSse2<false>(w.Rows(), fu, fv, kThreshold);
    const float s1 = WindowNearestScalar<true>(w.Rows(), fu, fv, kThreshold, across);
    const float v1 = WindowNearestSse2<true>(w.Rows(), fu, fv, kThreshold, across);
    ASSERT_EQ(s0, v0) << "trial " << trial;
    ASSERT_EQ(s1, v1) << "trial " << trial;
    matched += s0 < kNoMatch;
  }
  EXPECT_GT(matched, 15000);  // most windows hold an obstacle: the comparison is not of kNoMatch
}
#endif

#if defined(TESTBED_WINDOW_NEAREST_AVX2)
// The two-window form is the scalar one to the bit for both windows, on the random windows above
// (the second window's cells drawn independently of the first's).
TEST(WindowNearest, PairFormIsTheScalarFormToTheBit) {
  if (!__builtin_cpu_supports("avx2")) GTEST_SKIP() << "this CPU has no AVX2";
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f), angle(-3.2f, 3.2f);
  int matched = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const Window w0 = RandomWindow(rng);
    const Window w1 = RandomWindow(rng);
    const float fu0 = unit(rng), fv0 = unit(rng), fu1 = unit(rng), fv1 = unit(rng);
    const float b0 = angle(rng), b1 = angle(rng);
    const Across a0{std::cos(b0), std::sin(b0), unit(rng)};
    const Across a1{std::cos(b1), std::sin(b1), unit(rng)};
    float d0, d1, e0, e1;
    WindowNearestPairAvx2<false>(w0.Rows(), fu0, fv0, a0, w1.Rows(), fu1, fv1, a1, kThreshold, &d0,
                                 &d1);
    WindowNearestPairAvx2<true>(w0.Rows(), fu0, fv0, a0, w1.Rows(), fu1, fv1, a1, kThreshold, &e0,
                                &e1);
    ASSERT_EQ(d0, WindowNearestScalar<false>(w0.Rows(), fu0, fv0, kThreshold)) << trial;
    ASSERT_EQ(d1, WindowNearestScalar<false>(w1.Rows(), fu1, fv1, kThreshold)) << trial;
    ASSERT_EQ(e0, WindowNearestScalar<true>(w0.Rows(), fu0, fv0, kThreshold, a0)) << trial;
    ASSERT_EQ(e1, WindowNearestScalar<true>(w1.Rows(), fu1, fv1, kThreshold, a1)) << trial;
    matched += (d0 < kNoMatch) + (d1 < kNoMatch);
  }
  EXPECT_GT(matched, 30000);
}
#endif

}  // namespace
}  // namespace testbed::slam
