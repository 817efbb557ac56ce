// The scan matcher's per-return look-ups summed over a scan (slam/scan_matcher.cpp's Score and
// LogLikelihood, eq. (11) and p(z | m, x) of eq. (13)-(15), (17)): each return's squared distance
// to the nearest obstacle hit in the 3 x 3 cells around its end point (window_nearest.hpp), read
// from a particle's tiled grid, in the four-lane form or two returns a look-up where the CPU has
// AVX2, to the same float. Internal to the matcher; scan_matcher_test.cpp compares the forms.
#pragma once

#include <cassert>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include "slam/pose2.hpp"
#include "slam/prepared_scan.hpp"
#include "slam/tiled_grid.hpp"
#include "slam/window_nearest.hpp"

namespace testbed::slam::scan_distances {

// Read access with the last tile cached: consecutive returns of a scan mostly fall in one tile.
class TileReader {
 public:
  explicit TileReader(const TiledGrid& grid) : grid_(grid) {}
  const GridTile* Tile(int tx, int ty) {
    if (tx != tx_ || ty != ty_ || !valid_) {
      tile_ = grid_.FindTile(tx, ty);
      tx_ = tx;
      ty_ = ty;
      valid_ = true;
    }
    return tile_;
  }

 private:
  const TiledGrid& grid_;
  const GridTile* tile_ = nullptr;
  int tx_ = 0, ty_ = 0;
  bool valid_ = false;
};

// GMapping's free-cell check (MatcherOptions::front_check): WindowNearest over the 3 x 3 cells
// around cell coordinates (u, v) (cells, continuous), where a cell counts only when the cell at
// offset (ox, oy) from it, the one the beam crosses just before it (each offset in [-2, 2]), is not
// an obstacle: a cell that does not count is passed to it as unknown.
inline float NearestFrontChecked(TileReader& reader, double u, double v, int ox, int oy,
                                 int threshold_q) {
  const int cx = FloorToInt(u), cy = FloorToInt(v);
  const float fu = static_cast<float>(u - cx), fv = static_cast<float>(v - cy);
  GridCell cells[3][4] = {};  // unknown
  const int lx = cx & kTileMask, ly = cy & kTileMask;
  const int mx = 1 + std::abs(ox), my = 1 + std::abs(oy);
  if (lx >= mx && lx <= kTileSize - 1 - mx && ly >= my && ly <= kTileSize - 1 - my) {
    // The whole window (and its front cells) lies inside one tile: index it directly.
    const GridTile* t = reader.Tile(TileOf(cx), TileOf(cy));
    if (!t) return kNoMatch;
    const int front = oy * kTileSize + ox;
    const GridCell* row = &t->cells[(ly - 1) * kTileSize + lx];
    for (int j = 0; j < 3; ++j, row += kTileSize) {
      for (int i = -1; i <= 1; ++i) {
        if (!IsObstacle(row[i + front], threshold_q)) cells[j][i + 1] = row[i];
      }
    }
  } else {
    const GridCell unknown{};
    auto cell_at = [&](int x, int y) -> const GridCell& {
      const GridTile* t = reader.Tile(TileOf(x), TileOf(y));
      return t ? t->cells[CellIndex(x, y)] : unknown;
    };
    for (int j = 0; j < 3; ++j) {
      for (int i = 0; i < 3; ++i) {
        const int x = cx + i - 1, y = cy + j - 1;
        const GridCell& cell = cell_at(x, y);
        // The front cell is looked up only for an obstacle.
        if (IsObstacle(cell, threshold_q) && !IsObstacle(cell_at(x + ox, y + oy), threshold_q)) {
          cells[j][i] = cell;
        }
      }
    }
  }
  return WindowNearest<false>({{cells[0], cells[1], cells[2]}}, fu, fv, threshold_q);
}

// The 3 x 3 cells around cell (cx, cy) as the window's rows: in place when the window lies inside
// one tile (false when that tile was never allocated: no obstacle); else copied into `copy`, a
// never-allocated tile's cells as unknown.
[[gnu::always_inline]] inline bool WindowAt(TileReader& reader, int cx, int cy,
                                            GridCell (&copy)[3][4], WindowRows* w) {
  const int lx = cx & kTileMask, ly = cy & kTileMask;
  if (lx >= 1 && lx <= kTileSize - 2 && ly >= 1 && ly <= kTileSize - 2) {
    // The whole window lies inside one tile: its rows are read in place. The fourth cell the
    // vector forms load after the last row's third is the tile's next cell, or, at the tile's
    // last cell, the first bytes of GridTile::hits: inside the tile either way.
    static_assert(offsetof(GridTile, hits) >= sizeof(GridTile::cells) &&
                  sizeof(GridTile::hits) >= sizeof(GridCell));
    const GridTile* t = reader.Tile(TileOf(cx), TileOf(cy));
    if (!t) return false;
    const GridCell* row = &t->cells[(ly - 1) * kTileSize + lx - 1];
    *w = {{row, row + kTileSize, row + 2 * kTileSize}};
    return true;
  }
  for (int j = 0; j < 3; ++j) {
    for (int i = 0; i < 3; ++i) {
      const int x = cx + i - 1, y = cy + j - 1;
      const GridTile* t = reader.Tile(TileOf(x), TileOf(y));
      copy[j][i] = t ? t->cells[CellIndex(x, y)] : GridCell{};
    }
    copy[j][3] = GridCell{};
  }
  *w = {{copy[0], copy[1], copy[2]}};
  return true;
}

// The nearest obstacle among the 3 x 3 cells around cell coordinates (u, v) (cells, continuous),
// WindowNearest's distance (with kAcross, weighted as `across` says).
template <bool kAcross = false>
[[gnu::always_inline]] inline float Nearest(TileReader& reader, double u, double v, int threshold_q,
                                            const Across& across = {}) {
  const int cx = FloorToInt(u), cy = FloorToInt(v);
  GridCell copy[3][4];
  WindowRows w{};
  if (!WindowAt(reader, cx, cy, copy, &w)) return kNoMatch;
  return WindowNearest<kAcross>(w, static_cast<float>(u - cx), static_cast<float>(v - cy),
                                threshold_q, across);
}

// Base-frame points into cell coordinates at a pose, and their normals into the cell frame.
struct CellTransform {
  CellTransform(const TiledGrid& grid, const Pose2& pose)
      : cr(std::cos(pose.theta)),
        sr(std::sin(pose.theta)),
        c(cr * grid.inv_resolution()),
        s(sr * grid.inv_resolution()),
        px(pose.x * grid.inv_resolution()),
        py(pose.y * grid.inv_resolution()) {}
  double U(const MatchPoint& p) const { return px + c * p.x - s * p.y; }
  double V(const MatchPoint& p) const { return py + s * p.x + c * p.y; }
  // The point's normal in the cell frame and the weight of its distance along the surface: a
  // point without a normal counts its whole distance.
  Across AcrossOf(const MatchPoint& p, double along_weight) const {
    const bool normal = p.nx != 0.0 || p.ny != 0.0;
    return {static_cast<float>(cr * p.nx - sr * p.ny), static_cast<float>(sr * p.nx + cr * p.ny),
            normal ? static_cast<float>(along_weight) : 1.0f};
  }
  double cr, sr, c, s, px, py;
};

// True when even max_f for each of the `left` points (plus a margin far above the float
// rounding of a few hundred additions) keeps `sum` below `stop_below`.
inline bool CannotReach(float sum, std::size_t left, float max_f, float stop_below) {
  constexpr float kRoundingMargin = 0.01f;
  return sum + static_cast<float>(left) * max_f + kRoundingMargin < stop_below;
}

#if defined(TESTBED_WINDOW_NEAREST_AVX2)
// SumOverDistances without front_check, two points a look-up (WindowNearestPairAvx2): the same
// distances, added in the same order, the same early stops: the same float to the bit.
template <bool kAcross, class F>
[[gnu::target("avx2")]] float SumOverDistancesAvx2(const TiledGrid& grid, const Pose2& pose,
                                                   const std::vector<MatchPoint>& points,
                                                   int threshold_q, double along_weight, F&& f,
                                                   float stop_below, float max_f) {
  float sum = 0.0f;
  TileReader reader(grid);
  const CellTransform t(grid, pose);
  const __m256d pxy = _mm256_set_pd(t.py, t.px, t.py, t.px);
  const __m256d cs = _mm256_set_pd(t.s, t.c, t.s, t.c);
  const __m256d sc = _mm256_set_pd(t.c, t.s, t.c, t.s);
  const std::size_t n = points.size();
  std::size_t k = 0;
  for (; k + 1 < n; k += 2) {
    if ((k & 7) == 0 && CannotReach(sum, n - k, max_f, stop_below)) return sum;
    const MatchPoint &p0 = points[k], &p1 = points[k + 1];
    // (u0, v0, u1, v1) = CellTransform::U, V of both, each lane the same double operations:
    // u = (px + c x) - s y, v = (py + s x) + c y; then their floors and the offsets in the cell.
    const __m256d a = _mm256_add_pd(pxy, _mm256_mul_pd(cs, _mm256_set_pd(p1.x, p1.x, p0.x, p0.x)));
    const __m256d uv =
        _mm256_addsub_pd(a, _mm256_mul_pd(sc, _mm256_set_pd(p1.y, p1.y, p0.y, p0.y)));
    const __m256d floor = _mm256_floor_pd(uv);
    alignas(16) int cell[4];
    _mm_store_si128(reinterpret_cast<__m128i*>(cell), _mm256_cvttpd_epi32(floor));
    alignas(16) float offset[4];
    _mm_store_ps(offset, _mm256_cvtpd_ps(_mm256_sub_pd(uv, floor)));
    const float fu0 = offset[0], fv0 = offset[1], fu1 = offset[2], fv1 = offset[3];
    GridCell copy0[3][4], copy1[3][4];
    WindowRows w0{}, w1{};
    const bool in0 = WindowAt(reader, cell[0], cell[1], copy0, &w0);
    const bool in1 = WindowAt(reader, cell[2], cell[3], copy1, &w1);
    const Across a0 = kAcross ? t.AcrossOf(p0, along_weight) : Across{};
    const Across a1 = kAcross ? t.AcrossOf(p1, along_weight) : Across{};
    float d0 = kNoMatch, d1 = kNoMatch;
    if (in0 && in1) {
      WindowNearestPairAvx2<kAcross>(w0, fu0, fv0, a0, w1, fu1, fv1, a1, threshold_q, &d0, &d1);
    } else {
      if (in0) d0 = WindowNearest<kAcross>(w0, fu0, fv0, threshold_q, a0);
      if (in1) d1 = WindowNearest<kAcross>(w1, fu1, fv1, threshold_q, a1);
    }
    sum += f(d0);
    sum += f(d1);
  }
  if (k < n) {  // an odd count's last point
    if ((k & 7) == 0 && CannotReach(sum, n - k, max_f, stop_below)) return sum;
    const MatchPoint& p = points[k];
    sum += f(Nearest<kAcross>(reader, t.U(p), t.V(p), threshold_q,
                              kAcross ? t.AcrossOf(p, along_weight) : Across{}));
  }
  return sum;
}
#endif

// The sum over the points at `pose` of f(d2), d2 the squared nearest-obstacle distance (cells^2),
// in point order (the sum is a local, so it stays in a register); with `front_check`, the front
// cell is found sqrt(2) cells back along the beam (so that it is never the end point's own cell, as
// GMapping's freeCellRatio). With f <= max_f, the sum stops early, returning the partial sum, once
// even max_f for every point left (CannotReach) stays below `stop_below`: the caller only needs to
// know that the pose loses.
// With along_weight below 1, each point's distance along its surface (the normal's tangent) counts
// that much (WindowNearest<true>); 1: the plain distance, the only form without normals.
// With `pairs` (the CPU has AVX2), SumOverDistancesAvx2 does it without front_check.
template <class F>
float SumOverDistances(const TiledGrid& grid, const Pose2& pose,
                       const std::vector<MatchPoint>& points, int threshold_q, bool front_check,
                       double along_weight, bool pairs, F&& f,
                       float stop_below = -std::numeric_limits<float>::infinity(),
                       float max_f = 0.0f) {
#if defined(TESTBED_WINDOW_NEAREST_AVX2)
  if (pairs && !front_check) {
    return along_weight < 1.0 ? SumOverDistancesAvx2<true>(grid, pose, points, threshold_q,
                                                           along_weight, f, stop_below, max_f)
                              : SumOverDistancesAvx2<false>(grid, pose, points, threshold_q,
                                                            along_weight, f, stop_below, max_f);
  }
#else
  (void)pairs;
#endif
  float sum = 0.0f;
  TileReader reader(grid);
  const CellTransform t(grid, pose);
  const std::size_t n = points.size();
  for (std::size_t k = 0; k < n; ++k) {
    if ((k & 7) == 0 && CannotReach(sum, n - k, max_f, stop_below)) return sum;
    const MatchPoint& p = points[k];
    const double u = t.U(p), v = t.V(p);
    if (along_weight < 1.0) {
      assert(!front_check);  // RbpfOptionsError: not both
      sum += f(Nearest<true>(reader, u, v, threshold_q, t.AcrossOf(p, along_weight)));
      continue;
    }
    if (!front_check) {
      sum += f(Nearest(reader, u, v, threshold_q));
      continue;
    }
    const double back = std::sqrt(2.0);  // cells
    const double fu = u - back * (t.cr * p.ux - t.sr * p.uy);
    const double fv = v - back * (t.sr * p.ux + t.cr * p.uy);
    const int ox = FloorToInt(fu) - FloorToInt(u), oy = FloorToInt(fv) - FloorToInt(v);
    assert(ox >= -2 && ox <= 2 && oy >= -2 && oy <= 2);
    sum += f(NearestFrontChecked(reader, u, v, ox, oy, threshold_q));
  }
  return sum;
}

}  // namespace testbed::slam::scan_distances
