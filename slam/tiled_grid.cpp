#include "slam/tiled_grid.hpp"

#include <algorithm>
#include <cassert>

namespace testbed::slam {

namespace {
constexpr int kGrowMargin = 4;  // tiles added beyond the requested one, so growth is rare
}

void TiledGrid::Grow(int tx, int ty) {
  int x0 = tile_x0_, y0 = tile_y0_, x1 = tile_x0_ + tiles_x_, y1 = tile_y0_ + tiles_y_;
  if (tiles_x_ == 0) {
    x0 = x1 = tx;
    y0 = y1 = ty;
  }
  if (tx < x0) x0 = tx - kGrowMargin;
  if (ty < y0) y0 = ty - kGrowMargin;
  if (tx >= x1) x1 = tx + 1 + kGrowMargin;
  if (ty >= y1) y1 = ty + 1 + kGrowMargin;
  const int nx = x1 - x0, ny = y1 - y0;
  std::vector<TileRef> grown(static_cast<std::size_t>(nx) * ny);
  for (int iy = 0; iy < tiles_y_; ++iy) {
    for (int ix = 0; ix < tiles_x_; ++ix) {
      const std::size_t to =
          static_cast<std::size_t>(iy + tile_y0_ - y0) * nx + (ix + tile_x0_ - x0);
      grown[to] = std::move(index_[static_cast<std::size_t>(iy) * tiles_x_ + ix]);
    }
  }
  index_ = std::move(grown);
  tile_x0_ = x0;
  tile_y0_ = y0;
  tiles_x_ = nx;
  tiles_y_ = ny;
}

GridTile* TiledGrid::MutableTile(int tx, int ty) {
  if (tx < tile_x0_ || ty < tile_y0_ || tx >= tile_x0_ + tiles_x_ || ty >= tile_y0_ + tiles_y_) {
    Grow(tx, ty);
  }
  TileRef& slot = index_[static_cast<std::size_t>(ty - tile_y0_) * tiles_x_ + (tx - tile_x0_)];
  if (!slot) {
    slot = TileRef(new SharedTile());
  } else if (!slot.Unique()) {
    // Shared with another grid, which may be reading it on another thread: copy before writing
    // (the copy only reads), then drop our reference (a release decrement after the copy's reads).
    slot = TileRef(new SharedTile(*slot.get()));
  }
  // Else the only holder: Unique()'s acquire load ordered every earlier holder's reads of the tile
  // (on any thread, before its release decrement) before our writes.
  return slot.get();
}

void TiledGrid::AddLogOdds(int cx, int cy, double delta, double clamp) {
  GridTile* t = MutableTile(TileOf(cx), TileOf(cy));
  UpdateLogOdds(t->cells[CellIndex(cx, cy)], QuantiseLogOdds(delta), QuantiseLogOdds(clamp));
}

void TiledGrid::AddReturn(int cx, int cy, double delta, double clamp) {
  GridTile* t = MutableTile(TileOf(cx), TileOf(cy));
  UpdateLogOdds(t->cells[CellIndex(cx, cy)], QuantiseLogOdds(delta), QuantiseLogOdds(clamp));
  AddHit(*t, CellIndex(cx, cy), 0.5, 0.5);
}

bool TiledGrid::SharesTileWith(const TiledGrid& other, int tx, int ty) const {
  const GridTile* a = FindTile(tx, ty);
  return a != nullptr && a == other.FindTile(tx, ty);
}

bool TiledGrid::AllocatedCellBounds(int* min_cx, int* min_cy, int* max_cx, int* max_cy) const {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool any = false;
  for (int iy = 0; iy < tiles_y_; ++iy) {
    for (int ix = 0; ix < tiles_x_; ++ix) {
      if (!index_[static_cast<std::size_t>(iy) * tiles_x_ + ix]) continue;
      const int tx = ix + tile_x0_, ty = iy + tile_y0_;
      if (!any) {
        x0 = x1 = tx;
        y0 = y1 = ty;
        any = true;
      }
      x0 = std::min(x0, tx);
      y0 = std::min(y0, ty);
      x1 = std::max(x1, tx);
      y1 = std::max(y1, ty);
    }
  }
  if (!any) return false;
  *min_cx = x0 * kTileSize;
  *min_cy = y0 * kTileSize;
  *max_cx = (x1 + 1) * kTileSize;
  *max_cy = (y1 + 1) * kTileSize;
  return true;
}

int TiledGrid::AllocatedTiles() const {
  return static_cast<int>(
      std::count_if(index_.begin(), index_.end(), [](const TileRef& t) { return !!t; }));
}

}  // namespace testbed::slam
