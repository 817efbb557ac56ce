// The inverse sensor model, eq. (21)-(26): integrates one prepared scan into a particle's log-odds
// grid at a pose. Cells along a beam become more free, the cell of a return more occupied; beams
// without a return (or clipped at max_usable_range) only clear free space.
#pragma once

#include "slam/pose2.hpp"
#include "slam/prepared_scan.hpp"
#include "slam/tiled_grid.hpp"

namespace testbed::slam {

struct LogOddsUpdate {
  double occupied = 0.85;  ///< delta_l added to the cell of a return (eq. (24)), > 0
  double free = -0.4;  ///< delta_l added to each cell a beam crosses before its end (eq. (24)), < 0
  double clamp = 5.0;  ///< |l| never exceeds this (<= 15), so the map can still change its mind
};

/// A particle's occupancy grid, eq. (21)-(26): its cells, its update and when a cell is a wall.
struct MapOptions {
  double resolution = 0.05;  ///< metres per cell, in [0.001, 10]
  LogOddsUpdate log_odds;    ///< the inverse sensor model's increments (eq. (24))
  /// Matching and the search treat a cell as an obstacle when it was hit at least once and its l
  /// is above this. Below 0 a wall stays an obstacle though beams crossed it more often than they
  /// hit it (at a grazing angle neighbouring beams cross its cells), as GMapping's hit-ratio test
  /// keeps it. Measured (tools/bench-replay --crop full, seeds 1-16, mean ATE in m, match sigma
  /// 0.05) at 0, -2, -2.5, -3, -4: intel 0.074 0.066 0.063 0.068 0.067, aces 0.295 0.318 0.245
  /// 0.210 0.311.
  double occupied_log_odds = -2.5;
};

/// Eq. (24) with l_0 = 0 (eq. (25)) for every beam of `scan` taken at base pose `pose` (map frame).
/// Cells are traversed with integer Bresenham from the sensor's cell to the end cell (eq. (26):
/// each cell's range along the beam decides free / occupied / unknown). All free updates are
/// applied before the occupied ones, so a beam grazing a wall does not erase the wall another beam
/// of the same scan hit. Copy-on-write happens once per tile entered, not per cell.
void IntegrateScan(TiledGrid& grid, const Pose2& pose, const PreparedScan& scan,
                   const LogOddsUpdate& update);

}  // namespace testbed::slam
