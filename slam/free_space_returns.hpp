// Returns that land in space the map holds as free: a body moving through seen space (a person
// walking past, a cart), RbpfOptions::match.free_space_log_odds (key match_free_space_log_odds).
//
// Such a return explains nothing the map holds, so at the true pose it scores nothing; at a pose
// that moves it onto a nearby wall or table it scores, and it pulls the match there. As a hit it
// would also turn the cells a person crosses into walls (a cell hit once is an obstacle to the
// matcher, MapOptions::occupied_log_odds) for the next updates to match against. Hähnel, Triebel,
// Burgard and Thrun ("Map building with mobile robots in dynamic environments", ICRA 2003) leave
// such beams out of the map; here they are left out of the match and the weights, and the map
// still gets them as a weaker kind of hit: the cell's l rises as for a return but the cell is not
// marked hit, so an object that stays (a chair pushed into the aisle) raises it above the
// threshold within a few updates and is matched and mapped as any wall from then on.
#pragma once

#include "slam/pose2.hpp"
#include "slam/prepared_scan.hpp"
#include "slam/tiled_grid.hpp"

namespace testbed::slam {

/// Whether world point (x, y) (metres) lies in space `map` holds as free: its cell was observed,
/// is no obstacle (IsObstacle with `obstacle_q`), and has l at or below `free_q` (both fixed
/// point, QuantiseLogOdds), and no obstacle lies in the matcher's window around it
/// (NearestObstacleDistance2 finds none).
bool InSeenFreeSpace(const TiledGrid& map, int obstacle_q, int free_q, double x, double y);

/// Drops the match and likelihood points of `scan` that land, with the base at `reference` (map
/// frame), in seen free space (InSeenFreeSpace), and marks the map beams that do so
/// (MapBeam::in_free_space). Returns the number of map beams marked.
int SetAsideFreeSpaceReturns(const TiledGrid& map, int obstacle_q, int free_q,
                             const Pose2& reference, PreparedScan* scan);

}  // namespace testbed::slam
