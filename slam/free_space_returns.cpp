#include "slam/free_space_returns.hpp"

#include <cmath>

#include "slam/scan_matcher.hpp"

namespace testbed::slam {

bool InSeenFreeSpace(const TiledGrid& map, int obstacle_q, int free_q, double x, double y) {
  const double inv = map.inv_resolution();
  const int cx = FloorToInt(x * inv), cy = FloorToInt(y * inv);
  const GridTile* tile = map.FindTile(TileOf(cx), TileOf(cy));
  if (tile == nullptr) return false;
  const GridCell& cell = tile->cells[CellIndex(cx, cy)];
  const int q = LogOddsQ(cell);
  if (q == kUnknownQ || IsObstacle(cell, obstacle_q) || q > free_q) return false;
  return NearestObstacleDistance2(map, x, y, static_cast<float>(obstacle_q) / kLogOddsScale) >=
         kNoMatch;
}

int SetAsideFreeSpaceReturns(const TiledGrid& map, int obstacle_q, int free_q,
                             const Pose2& reference, PreparedScan* scan) {
  const double c = std::cos(reference.theta), s = std::sin(reference.theta);
  auto free = [&](double bx, double by) {
    return InSeenFreeSpace(map, obstacle_q, free_q, reference.x + c * bx - s * by,
                           reference.y + s * bx + c * by);
  };
  KeepReturnsIf([&](const MatchPoint& p) { return !free(p.x, p.y); }, scan);
  int marked = 0;
  for (MapBeam& beam : scan->map_beams) {
    if (beam.hit && free(beam.end.x, beam.end.y)) {
      beam.in_free_space = true;
      ++marked;
    }
  }
  return marked;
}

}  // namespace testbed::slam
