// The returns a scan may be matched and weighed with: the frontier rule behind
// RbpfOptions::match.within_reach (key match_within_reach) (docs/METHOD.md, the note after eq.
// (11)).
//
// A return that lands where the map holds no wall yet pulls the pose: a pose that moves it back
// onto the mapped part of the wall scores higher. A short scan has many such returns after every
// step (a 4 m scan 0.25 m further on), and the pull adds up: along a corridor the path comes out
// short. Scoring only the returns the scans before could have mapped, plus those that
// land on walls the map already holds (a place seen before), removes the pull and keeps what a
// revisit sees.
#pragma once

#include "slam/pose2.hpp"
#include "slam/prepared_scan.hpp"
#include "slam/sensor_data.hpp"
#include "slam/tiled_grid.hpp"

namespace testbed::slam {

/// Metres: the farthest finite return of `scan` no farther than `usable` (and its range_max), or 0
/// when it has none: how far from its sensor that scan mapped walls. A depth camera's virtual scan
/// may declare 4 m and return only to 3.5 m, so the declared range would overstate the reach.
double FarthestReturn(const LaserScan& scan, double usable);

/// Keeps the match and likelihood points of `scan` within `reach` metres of its sensor.
void KeepReturnsWithin(double reach, PreparedScan* scan);

/// Keeps the match and likelihood points of `scan` that lie within `reach` metres of its sensor,
/// or that land, with the base at `reference` (map frame), within one cell of the mean hit
/// position of an obstacle cell of `map` (IsObstacle with `threshold`, log-odds). The map beams
/// stay. The same set is then scored at every candidate pose of every particle.
void KeepReachableReturns(const TiledGrid& map, float threshold, const Pose2& reference,
                          double reach, PreparedScan* scan);

}  // namespace testbed::slam
