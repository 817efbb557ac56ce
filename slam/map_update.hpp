// The inverse sensor model, eq. (21)-(26): integrates one prepared scan into a particle's log-odds
// grid at a pose. Cells along a beam become more free, the cell of a return more occupied; beams
// without a return (or clipped at max_usable_range) only clear free space.
#pragma once

#include "slam/pose2.hpp"
#include "slam/prepared_scan.hpp"
#include "slam/tiled_grid.hpp"

namespace testbed::slam {

struct LogOddsUpdate {
  double occupied = 0.85;  ///< delta_l added to the cell of a return (eq. (24))
  double free = -0.4;      ///< delta_l added to each cell a beam crosses before its end (eq. (24))
  double clamp = 5.0;      ///< |l| never exceeds this, so the map can still change its mind
};

/// Eq. (24) with l_0 = 0 (eq. (25)) for every beam of `scan` taken at base pose `pose` (map frame).
/// Cells are traversed with integer Bresenham from the sensor's cell to the end cell (eq. (26):
/// each cell's range along the beam decides free / occupied / unknown). All free updates are
/// applied before the occupied ones, so a beam grazing a wall does not erase the wall another beam
/// of the same scan hit. Copy-on-write happens once per tile entered, not per cell.
void IntegrateScan(TiledGrid& grid, const Pose2& pose, const PreparedScan& scan,
                   const LogOddsUpdate& update);

}  // namespace testbed::slam
