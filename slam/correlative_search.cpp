#include "slam/correlative_search.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

#if defined(__SSE2__)
#include <xmmintrin.h>
#endif

namespace testbed::slam {

LikelihoodField BuildLikelihoodField(const TiledGrid& grid, int threshold_q, double min_x,
                                     double min_y, double max_x, double max_y, double sigma,
                                     int factor, ThreadPool* pool) {
  assert(factor >= 1);
  LikelihoodField f;
  f.resolution = grid.resolution() * factor;
  const double inv = 1.0 / f.resolution;
  f.min_cx = FloorToInt(min_x * inv);
  f.min_cy = FloorToInt(min_y * inv);
  f.width = std::max(1, FloorToInt(max_x * inv) - f.min_cx + 1);
  f.height = std::max(1, FloorToInt(max_y * inv) - f.min_cy + 1);
  f.value.assign(static_cast<std::size_t>(f.width) * f.height, 0.0f);
  // The kernel out to 3 sigma, in cells; every obstacle cell raises the field around it to the
  // kernel (a max, so the field is the kernel of the nearest obstacle's distance).
  const int r = std::max(1, static_cast<int>(std::ceil(3.0 * sigma * inv)));
  const int side = 2 * r + 1;
  std::vector<float> kernel(static_cast<std::size_t>(side) * side);
  const double k = -0.5 * f.resolution * f.resolution / (sigma * sigma);
  for (int j = -r; j <= r; ++j) {
    for (int i = -r; i <= r; ++i) {
      kernel[static_cast<std::size_t>(j + r) * side + (i + r)] =
          static_cast<float>(std::exp(k * (i * i + j * j)));
    }
  }
  // Obstacles up to r field cells outside the rectangle still shape it (bounds in map cells).
  // With a pool, bands of field rows are raised on its threads, each from the obstacles within r
  // of its band: a max does not depend on the order, so the field is the same.
  const int bands = pool ? std::min(f.height, pool->threads()) : 1;
  auto raise_band = [&](int band) {
    const int row0 = band * f.height / bands, row1 = (band + 1) * f.height / bands;  // [row0, row1)
    const int x0 = (f.min_cx - r) * factor, x1 = (f.min_cx + f.width + r) * factor;
    const int y0 = (f.min_cy + row0 - r) * factor, y1 = (f.min_cy + row1 + r) * factor;
    for (int ty = TileOf(y0); ty <= TileOf(y1 - 1); ++ty) {
      for (int tx = TileOf(x0); tx <= TileOf(x1 - 1); ++tx) {
        const GridTile* t = grid.FindTile(tx, ty);
        if (!t) continue;
        for (int ly = 0; ly < kTileSize; ++ly) {
          for (int lx = 0; lx < kTileSize; ++lx) {
            if (!IsObstacle(t->cells[ly * kTileSize + lx], threshold_q)) continue;
            // Field cell of the map cell (floor division: map cells may be negative).
            const int mx = tx * kTileSize + lx, my = ty * kTileSize + ly;
            const int cx = (mx >= 0 ? mx / factor : -((-mx + factor - 1) / factor)) - f.min_cx;
            const int cy = (my >= 0 ? my / factor : -((-my + factor - 1) / factor)) - f.min_cy;
            if (cx < -r || cy < row0 - r || cx >= f.width + r || cy >= row1 + r) continue;
            const int i0 = std::max(-r, -cx), i1 = std::min(r, f.width - 1 - cx);
            const int j0 = std::max(-r, row0 - cy), j1 = std::min(r, row1 - 1 - cy);
            for (int j = j0; j <= j1; ++j) {
              float* row = &f.value[static_cast<std::size_t>(cy + j) * f.width + cx];
              const float* kr = &kernel[static_cast<std::size_t>(j + r) * side + r];
              for (int i = i0; i <= i1; ++i) row[i] = std::max(row[i], kr[i]);
            }
          }
        }
      }
    }
  };
  if (bands > 1) {
    pool->ParallelFor(bands, raise_band);
  } else {
    raise_band(0);
  }
  return f;
}

namespace {

// The window's lattice in field cells: offsets -n_lin..n_lin of `step` cells each side, headings
// -n_ang..n_ang of the window's step_angular.
struct Lattice {
  int step = 1;
  int n_lin = 0;
  int n_ang = 0;
};

// Per-thread buffers of one heading's sums.
struct HeadingScratch {
  std::vector<int> cu, cv, cell;
  std::vector<float> row_sums;
  HeadingScratch(std::size_t points, int n_lin)
      : cu(points), cv(points), cell(points), row_sums(static_cast<std::size_t>(2 * n_lin + 1)) {}
};

// Keeps `r` in *best when it is strictly better (the first best in the order searched), and
// counts its poses.
void Merge(const CorrelativeResult& r, CorrelativeResult* best) {
  best->evaluated += r.evaluated;
  if (r.objective > best->objective) {
    best->objective = r.objective;
    best->pose = r.pose;
  }
}

// Every position of the window at one heading, in row order.
CorrelativeResult SearchHeading(const LikelihoodField& field, const std::vector<MatchPoint>& points,
                                const Pose2& centre, double theta, const Lattice& lattice,
                                const MotionPrior& prior, double prior_weight,
                                HeadingScratch* scratch) {
  const double inv = 1.0 / field.resolution;
  const int step = lattice.step, n_lin = lattice.n_lin;
  const std::size_t n = points.size();
  std::vector<int>& cu = scratch->cu;
  std::vector<int>& cv = scratch->cv;
  std::vector<int>& cell = scratch->cell;
  std::vector<float>& row_sums = scratch->row_sums;
  const float* value = field.value.data();
  CorrelativeResult best{centre, -std::numeric_limits<double>::infinity(), 0};
  const double c = std::cos(theta), s = std::sin(theta);
  // Cells of the points at the window's centre position, relative to the field, and their
  // bounding box: when every offset of the window keeps every point inside the field (the
  // search's own fields are built so), the sums index the field without bounds tests.
  int u_min = std::numeric_limits<int>::max(), u_max = std::numeric_limits<int>::min();
  int v_min = u_min, v_max = u_max;
  for (std::size_t k = 0; k < n; ++k) {
    const MatchPoint& p = points[k];
    cu[k] = FloorToInt((centre.x + c * p.x - s * p.y) * inv) - field.min_cx;
    cv[k] = FloorToInt((centre.y + s * p.x + c * p.y) * inv) - field.min_cy;
    cell[k] = cv[k] * field.width + cu[k];
    u_min = std::min(u_min, cu[k]);
    u_max = std::max(u_max, cu[k]);
    v_min = std::min(v_min, cv[k]);
    v_max = std::max(v_max, cv[k]);
  }
  const int reach = n_lin * step;
  const bool inside = n == 0 || (u_min - reach >= 0 && v_min - reach >= 0 &&
                                 u_max + reach < field.width && v_max + reach < field.height);
  const int side = 2 * n_lin + 1;
  for (int oy = -n_lin; oy <= n_lin; ++oy) {
    const int dy = oy * step;
    // The field sums of the row's poses, each over the points in order (the order fixes the
    // float result); four poses at a time when no test is needed, so that their additions
    // overlap instead of waiting on one another.
    int i = 0;
    if (inside) {
#if defined(__SSE2__)
      if (step == 1) {
        // Eight neighbouring poses: their cells of a point are eight consecutive floats, summed
        // in two four-lane registers, each lane in point order (the same floats as one by one).
        for (; i + 8 <= side; i += 8) {
          const int o = dy * field.width + (i - n_lin);
          __m128 a = _mm_setzero_ps(), b = _mm_setzero_ps();
          for (std::size_t k = 0; k < n; ++k) {
            const float* f = value + (cell[k] + o);
            a = _mm_add_ps(a, _mm_loadu_ps(f));
            b = _mm_add_ps(b, _mm_loadu_ps(f + 4));
          }
          _mm_storeu_ps(&row_sums[static_cast<std::size_t>(i)], a);
          _mm_storeu_ps(&row_sums[static_cast<std::size_t>(i) + 4], b);
        }
      }
#endif
      for (; i + 4 <= side; i += 4) {
        // Indices stay within the field (inside), so no pointer leaves the array.
        const int o = dy * field.width + (i - n_lin) * step;
        float s0 = 0.0f, s1 = 0.0f, s2 = 0.0f, s3 = 0.0f;
        for (std::size_t k = 0; k < n; ++k) {
          const float* f = value + (cell[k] + o);
          s0 += f[0];
          s1 += f[step];
          s2 += f[2 * step];
          s3 += f[3 * step];
        }
        row_sums[i] = s0;
        row_sums[i + 1] = s1;
        row_sums[i + 2] = s2;
        row_sums[i + 3] = s3;
      }
      if (i < side) {
        // The last one or three poses (a row is 2 n + 1 wide: all of a window of +-1 step), side
        // by side as above.
        const int o = dy * field.width + (i - n_lin) * step;
        const int left = side - i;
        float s0 = 0.0f, s1 = 0.0f, s2 = 0.0f;
        for (std::size_t k = 0; k < n; ++k) {
          const float* f = value + (cell[k] + o);
          s0 += f[0];
          if (left > 1) s1 += f[step];
          if (left > 2) s2 += f[2 * step];
        }
        row_sums[i] = s0;
        if (left > 1) row_sums[i + 1] = s1;
        if (left > 2) row_sums[i + 2] = s2;
        i = side;
      }
    }
    for (; i < side; ++i) {
      const int dx = (i - n_lin) * step;
      float sum = 0.0f;
      for (std::size_t k = 0; k < n; ++k) {
        const int u = cu[k] + dx, v = cv[k] + dy;
        if (u < 0 || v < 0 || u >= field.width || v >= field.height) continue;
        sum += value[static_cast<std::size_t>(v) * field.width + u];
      }
      row_sums[i] = sum;
    }
    for (int ox = -n_lin; ox <= n_lin; ++ox) {
      const int dx = ox * step;
      const Pose2 pose{centre.x + dx * field.resolution, centre.y + dy * field.resolution, theta};
      const double objective =
          row_sums[ox + n_lin] +
          (prior_weight > 0.0 ? prior_weight * prior.LogLikelihood(pose) : 0.0);
      ++best.evaluated;
      if (objective > best.objective) {
        best.objective = objective;
        best.pose = pose;
      }
    }
  }
  return best;
}

}  // namespace

CorrelativeResult CorrelativeSearch(const LikelihoodField& field,
                                    const std::vector<MatchPoint>& points, const Pose2& centre,
                                    const CorrelativeWindow& window, const MotionPrior& prior,
                                    double prior_weight, ThreadPool* pool) {
  assert(window.step_linear > 0.0 && window.step_angular > 0.0);
  const double inv = 1.0 / field.resolution;
  Lattice lattice;
  lattice.step = std::max(1, static_cast<int>(std::lround(window.step_linear * inv)));
  lattice.n_lin = static_cast<int>(window.linear * inv) / lattice.step;  // offsets each side
  lattice.n_ang = static_cast<int>(window.angular / window.step_angular);
  const int headings = 2 * lattice.n_ang + 1;
  auto heading = [&](int h) {
    return NormalizeAngle(centre.theta + (h - lattice.n_ang) * window.step_angular);
  };
  const CorrelativeResult none{centre, -std::numeric_limits<double>::infinity(), 0};
  // Contiguous runs of headings, one per thread of the pool (one run without it), merged in
  // heading order: the same result whatever the thread count.
  const int chunks = pool ? std::min(headings, pool->threads()) : 1;
  std::vector<CorrelativeResult> part(static_cast<std::size_t>(chunks), none);
  auto run = [&](int k) {
    HeadingScratch scratch(points.size(), lattice.n_lin);
    for (int h = k * headings / chunks; h < (k + 1) * headings / chunks; ++h) {
      Merge(
          SearchHeading(field, points, centre, heading(h), lattice, prior, prior_weight, &scratch),
          &part[static_cast<std::size_t>(k)]);
    }
  };
  if (chunks > 1) {
    pool->ParallelFor(chunks, run);
  } else {
    run(0);
  }
  CorrelativeResult best = none;
  for (const CorrelativeResult& r : part) Merge(r, &best);
  return best;
}

namespace {

// One level of the search: a field of `factor` map cells and kernel `sigma` over the reach of
// `points` from the window around `centre`, then the exhaustive search of the window on it.
CorrelativeResult SearchLevel(const TiledGrid& map, int threshold_q,
                              const std::vector<MatchPoint>& points, double far,
                              const Pose2& centre, const CorrelativeWindow& window, double sigma,
                              int factor, const MotionPrior& prior, double prior_weight,
                              ThreadPool* pool) {
  const double reach = far + window.linear + 3.0 * sigma;
  const LikelihoodField field =
      BuildLikelihoodField(map, threshold_q, centre.x - reach, centre.y - reach, centre.x + reach,
                           centre.y + reach, sigma, factor, pool);
  return CorrelativeSearch(field, points, centre, window, prior, prior_weight, pool);
}

}  // namespace

WindowSigmas StepWindowSigmas(const Eigen::Matrix3d& step_covariance,
                              const SearchOptions& options) {
  const double k = options.window_sigmas;
  return {k * std::sqrt(std::max(step_covariance(0, 0), step_covariance(1, 1))),
          k * std::sqrt(step_covariance(2, 2))};
}

SearchResult SearchMotionCorrection(const TiledGrid& map, int threshold_q, const MotionPrior& prior,
                                    const Eigen::Matrix3d& step_covariance,
                                    const std::vector<MatchPoint>& match_points,
                                    const SearchOptions& options, bool whole_circle,
                                    ThreadPool* pool) {
  Pose2 centre = prior.Mean();
  // The returns within options.range (all of them if fewer than 10 are): near structure fixes the
  // pose, and a small field is cheap to build.
  std::vector<MatchPoint> points;
  double far = 0.0, far_all = 0.0;  // farthest return searched, farthest of all
  for (const MatchPoint& p : match_points) {
    const double r = std::hypot(p.x, p.y);
    far_all = std::max(far_all, r);
    if (r <= options.range) {
      points.push_back(p);
      far = std::max(far, r);
    }
  }
  if (points.size() < 10) {
    points = match_points;
    far = far_all;
  }
  far = std::max(far, 1.0);
  SearchResult result;
  const double resolution = map.resolution();
  const double sigma_coarse = 2.0 * options.kernel_sigma;
  // Level 1: the step's motion uncertainty (widened to what the climb cannot reach alone) on a
  // field of twice the cell size and twice the kernel; level 2: one coarse step around its best.
  CorrelativeWindow coarse;
  const WindowSigmas sigmas = StepWindowSigmas(step_covariance, options);
  coarse.linear = std::clamp(sigmas.linear, options.min_linear, options.max_linear);
  coarse.angular = std::clamp(sigmas.angular, options.min_angular, options.max_angular);
  coarse.step_linear = 2.0 * resolution;
  // A heading step that moves the farthest return used by half a kernel width.
  coarse.step_angular = std::min(0.5 * sigma_coarse / far, 0.05);
  if (whole_circle) {
    // Level 0: every heading, on a field of four times the cells and kernel.
    const double sigma_wide = 4.0 * options.kernel_sigma;
    CorrelativeWindow wide;
    wide.step_linear = 4.0 * resolution;
    wide.step_angular = std::min(0.5 * sigma_wide / far, 0.05);
    wide.linear = std::max(coarse.linear, options.recover_linear);
    wide.angular = M_PI;
    const CorrelativeResult r0 = SearchLevel(map, threshold_q, points, far, centre, wide,
                                             sigma_wide, 4, prior, options.prior_weight, pool);
    result.evaluated += r0.evaluated;
    centre = r0.pose;
    coarse.linear = wide.step_linear;
    coarse.angular = wide.step_angular;
  }
  const CorrelativeResult r1 = SearchLevel(map, threshold_q, points, far, centre, coarse,
                                           sigma_coarse, 2, prior, options.prior_weight, pool);
  CorrelativeWindow fine;
  fine.linear = coarse.step_linear;
  fine.angular = coarse.step_angular;
  fine.step_linear = resolution;
  fine.step_angular = std::min(0.5 * options.kernel_sigma / far, 0.5 * coarse.step_angular);
  const CorrelativeResult r2 =
      SearchLevel(map, threshold_q, points, far, r1.pose, fine, options.kernel_sigma, 1, prior,
                  options.prior_weight, pool);
  result.evaluated += r1.evaluated + r2.evaluated;
  result.correction = Between(prior.Previous(), r2.pose);
  const double prior_part =
      options.prior_weight > 0.0 ? options.prior_weight * prior.LogLikelihood(r2.pose) : 0.0;
  result.score_fraction = (r2.objective - prior_part) / static_cast<double>(points.size());
  return result;
}

}  // namespace testbed::slam
