#include "slam/correlative_search.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace testbed::slam {

LikelihoodField BuildLikelihoodField(const TiledGrid& grid, int threshold_q, double min_x,
                                     double min_y, double max_x, double max_y, double sigma) {
  LikelihoodField f;
  f.resolution = grid.resolution();
  const double inv = grid.inv_resolution();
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
  // Obstacles up to r cells outside the rectangle still shape it.
  const int x0 = f.min_cx - r, y0 = f.min_cy - r;
  const int x1 = f.min_cx + f.width + r, y1 = f.min_cy + f.height + r;
  for (int ty = TileOf(y0); ty <= TileOf(y1 - 1); ++ty) {
    for (int tx = TileOf(x0); tx <= TileOf(x1 - 1); ++tx) {
      const GridTile* t = grid.FindTile(tx, ty);
      if (!t) continue;
      for (int ly = 0; ly < kTileSize; ++ly) {
        for (int lx = 0; lx < kTileSize; ++lx) {
          if (!IsObstacle(t->cells[ly * kTileSize + lx], threshold_q)) continue;
          const int cx = tx * kTileSize + lx - f.min_cx, cy = ty * kTileSize + ly - f.min_cy;
          const int i0 = std::max(-r, -cx), i1 = std::min(r, f.width - 1 - cx);
          const int j0 = std::max(-r, -cy), j1 = std::min(r, f.height - 1 - cy);
          for (int j = j0; j <= j1; ++j) {
            float* row = &f.value[static_cast<std::size_t>(cy + j) * f.width + cx];
            const float* kr = &kernel[static_cast<std::size_t>(j + r) * side + r];
            for (int i = i0; i <= i1; ++i) row[i] = std::max(row[i], kr[i]);
          }
        }
      }
    }
  }
  return f;
}

CorrelativeResult CorrelativeSearch(const LikelihoodField& field,
                                    const std::vector<MatchPoint>& points, const Pose2& centre,
                                    const CorrelativeWindow& window, const MotionPrior& prior,
                                    double prior_weight) {
  assert(window.step_linear > 0.0 && window.step_angular > 0.0);
  const double inv = 1.0 / field.resolution;
  const int step = std::max(1, static_cast<int>(std::lround(window.step_linear * inv)));
  const int n_lin = static_cast<int>(window.linear * inv) / step;  // offsets each side
  const int n_ang = static_cast<int>(window.angular / window.step_angular);
  CorrelativeResult best{centre, -std::numeric_limits<double>::infinity(), 0};
  std::vector<int> cu(points.size()), cv(points.size());
  for (int a = -n_ang; a <= n_ang; ++a) {
    const double theta = NormalizeAngle(centre.theta + a * window.step_angular);
    const double c = std::cos(theta), s = std::sin(theta);
    // Cells of the points at the window's centre position, relative to the field.
    for (std::size_t k = 0; k < points.size(); ++k) {
      const MatchPoint& p = points[k];
      cu[k] = FloorToInt((centre.x + c * p.x - s * p.y) * inv) - field.min_cx;
      cv[k] = FloorToInt((centre.y + s * p.x + c * p.y) * inv) - field.min_cy;
    }
    for (int oy = -n_lin; oy <= n_lin; ++oy) {
      for (int ox = -n_lin; ox <= n_lin; ++ox) {
        const int dx = ox * step, dy = oy * step;
        float sum = 0.0f;
        for (std::size_t k = 0; k < points.size(); ++k) {
          const int u = cu[k] + dx, v = cv[k] + dy;
          if (u < 0 || v < 0 || u >= field.width || v >= field.height) continue;
          sum += field.value[static_cast<std::size_t>(v) * field.width + u];
        }
        const Pose2 pose{centre.x + dx * field.resolution, centre.y + dy * field.resolution, theta};
        const double objective =
            sum + (prior_weight > 0.0 ? prior_weight * prior.LogLikelihood(pose) : 0.0);
        ++best.evaluated;
        if (objective > best.objective) {
          best.objective = objective;
          best.pose = pose;
        }
      }
    }
  }
  return best;
}

}  // namespace testbed::slam
