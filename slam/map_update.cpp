#include "slam/map_update.hpp"

#include <cmath>
#include <cstdlib>

namespace testbed::slam {

namespace {

// Caches the tile last written, so a run of cells in one tile costs one copy-on-write check.
class TileWriter {
 public:
  explicit TileWriter(TiledGrid& grid) : grid_(grid) {}
  GridTile& Tile(int cx, int cy) {
    const int tx = TileOf(cx), ty = TileOf(cy);
    if (tile_ == nullptr || tx != tx_ || ty != ty_) {
      tile_ = grid_.MutableTile(tx, ty);
      tx_ = tx;
      ty_ = ty;
    }
    return *tile_;
  }
  void Add(int cx, int cy, int delta_q, int clamp_q) {
    UpdateLogOdds(Tile(cx, cy).cells[CellIndex(cx, cy)], delta_q, clamp_q);
  }
  // A return at (x, y) in cell units: occupied update plus the cell's mean hit position.
  void AddReturn(double x, double y, int delta_q, int clamp_q) {
    const int cx = FloorToInt(x), cy = FloorToInt(y);
    GridTile& t = Tile(cx, cy);
    UpdateLogOdds(t.cells[CellIndex(cx, cy)], delta_q, clamp_q);
    AddHit(t, CellIndex(cx, cy), x - cx, y - cy);
  }
  // A return in space the map held as free: l rises, the cell is not marked hit.
  void RaiseUnmarked(double x, double y, int delta_q, int clamp_q) {
    const int cx = FloorToInt(x), cy = FloorToInt(y);
    UpdateLogOdds(Tile(cx, cy).cells[CellIndex(cx, cy)], delta_q, clamp_q, false);
  }

 private:
  TiledGrid& grid_;
  GridTile* tile_ = nullptr;
  int tx_ = 0, ty_ = 0;
};

}  // namespace

void IntegrateScan(TiledGrid& grid, const Pose2& pose, const PreparedScan& scan,
                   const LogOddsUpdate& update) {
  const int occupied_q = QuantiseLogOdds(update.occupied), free_q = QuantiseLogOdds(update.free);
  const int clamp_q = QuantiseLogOdds(update.clamp);
  const double inv = grid.inv_resolution();
  const double c = std::cos(pose.theta) * inv, s = std::sin(pose.theta) * inv;
  const double px = pose.x * inv, py = pose.y * inv;
  // Base-frame point -> map cell coordinates (continuous).
  auto to_cells = [&](const BasePoint& p, double* u, double* v) {
    *u = px + c * p.x - s * p.y;
    *v = py + s * p.x + c * p.y;
  };
  double su = 0.0, sv = 0.0;
  to_cells(scan.sensor, &su, &sv);
  const int x0 = FloorToInt(su), y0 = FloorToInt(sv);
  TileWriter writer(grid);
  // Free cells: integer Bresenham from the sensor cell up to (not including) the end cell.
  for (const MapBeam& beam : scan.map_beams) {
    double eu = 0.0, ev = 0.0;
    to_cells(beam.end, &eu, &ev);
    const int x1 = FloorToInt(eu), y1 = FloorToInt(ev);
    const int dx = std::abs(x1 - x0), dy = -std::abs(y1 - y0);
    const int sx = x0 < x1 ? 1 : -1, sy = y0 < y1 ? 1 : -1;
    int err = dx + dy, x = x0, y = y0;
    while (x != x1 || y != y1) {
      // One tile lookup per tile the beam enters; inside it, cells are indexed directly.
      GridTile& tile = writer.Tile(x, y);
      int lx = x & kTileMask, ly = y & kTileMask;
      do {
        UpdateLogOdds(tile.cells[ly * kTileSize + lx], free_q, clamp_q);
        const int e2 = 2 * err;
        if (e2 >= dy) {
          err += dy;
          x += sx;
          lx += sx;
        }
        if (e2 <= dx) {
          err += dx;
          y += sy;
          ly += sy;
        }
      } while ((x != x1 || y != y1) && static_cast<unsigned>(lx) < kTileSize &&
               static_cast<unsigned>(ly) < kTileSize);
    }
    // A free-only beam also clears its last cell: nothing was seen there either.
    if (!beam.hit) writer.Add(x1, y1, free_q, clamp_q);
  }
  for (const MapBeam& beam : scan.map_beams) {
    if (!beam.hit) continue;
    double eu = 0.0, ev = 0.0;
    to_cells(beam.end, &eu, &ev);
    if (beam.in_free_space) {
      writer.RaiseUnmarked(eu, ev, occupied_q, clamp_q);
    } else {
      writer.AddReturn(eu, ev, occupied_q, clamp_q);
    }
  }
}

}  // namespace testbed::slam
