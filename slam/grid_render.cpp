#include "slam/grid_render.hpp"

#include <algorithm>
#include <cmath>

namespace testbed::slam {

ProbabilityGrid RenderProbabilityGrid(const TiledGrid& grid) {
  ProbabilityGrid out;
  out.resolution = grid.resolution();
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  if (!grid.AllocatedCellBounds(&x0, &y0, &x1, &y1)) return out;
  // Tighten the tile bounds to the observed cells.
  int ox0 = x1, oy0 = y1, ox1 = x0 - 1, oy1 = y0 - 1;
  for (int cy = y0; cy < y1; ++cy) {
    for (int cx = x0; cx < x1; ++cx) {
      if (std::isnan(grid.Get(cx, cy))) continue;
      ox0 = std::min(ox0, cx);
      oy0 = std::min(oy0, cy);
      ox1 = std::max(ox1, cx);
      oy1 = std::max(oy1, cy);
    }
  }
  if (ox1 < ox0) return out;
  out.width = ox1 - ox0 + 1;
  out.height = oy1 - oy0 + 1;
  out.origin_x = ox0 * grid.resolution();
  out.origin_y = oy0 * grid.resolution();
  out.probability.resize(static_cast<std::size_t>(out.width) * out.height);
  for (int row = 0; row < out.height; ++row) {
    for (int col = 0; col < out.width; ++col) {
      const float l = grid.Get(ox0 + col, oy0 + row);
      out.probability[static_cast<std::size_t>(row) * out.width + col] =
          std::isnan(l) ? -1.0f : 1.0f - 1.0f / (1.0f + std::exp(l));
    }
  }
  return out;
}

}  // namespace testbed::slam
