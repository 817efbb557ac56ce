// The returns a scan may be matched and weighed with: the frontier rule behind
// RbpfOptions::match.within_reach (key match_within_reach) (docs/METHOD.md, the note after eq.
// (11)).
//
// A return that lands where the map holds no wall yet pulls the pose: a pose that moves it back
// onto the mapped part of the wall scores higher. A short scan has many such returns after every
// step (a 4 m scan 0.25 m further on), and the pull adds up: along a corridor the path comes out
// short. Scoring only the returns the scans before could have mapped, plus those that land on
// walls the map holds (a place seen before), removes the pull and keeps what a revisit sees. A wall
// the last scans mapped ends where they stopped seeing it, and a return just past that end also
// lands within a cell of it; so at the end of the sensor's range such a return counts only where
// the map held the wall a max range of travel ago (slam/map_history.hpp) or a recent scan saw it
// well inside its range and field of view.
#pragma once

#include <vector>

#include "slam/pose2.hpp"
#include "slam/prepared_scan.hpp"
#include "slam/sensor_data.hpp"
#include "slam/tiled_grid.hpp"

namespace testbed::slam {

/// Metres: the farthest finite return of `scan` no farther than `usable` (and its range_max), or 0
/// when it has none: how far from its sensor that scan mapped walls. A depth camera's virtual scan
/// may declare 4 m and return only to 3.5 m, so the declared range would overstate the reach.
double FarthestReturn(const LaserScan& scan, double usable);

/// Where a processed scan could have mapped walls: its sensor's pose (map frame, at the best
/// particle's pose), its field of view and its farthest return.
struct ScanView {
  Pose2 sensor;            ///< map frame
  double angle_min = 0.0;  ///< radians, sensor frame: the first beam
  double angle_max = 0.0;  ///< radians, sensor frame: the last beam
  double reach = 0.0;      ///< metres: FarthestReturn
};

/// The view of `scan` taken with the base at `base` (map frame); reach as FarthestReturn(scan,
/// usable).
ScanView ViewOf(const LaserScan& scan, const Pose2& base, double usable);

/// Whether `view` saw the map point (x, y) at least `margin` metres inside its reach and inside
/// its field of view (the margin as an angle at that range).
bool Sees(const ScanView& view, double x, double y, double margin);

/// Keeps the match and likelihood points of `scan` within `reach` metres of its sensor.
void KeepReturnsWithin(double reach, PreparedScan* scan);

/// The returns of `points` within `reach` metres of `sensor` (base frame), in their order.
std::vector<MatchPoint> ReturnsWithin(const std::vector<MatchPoint>& points,
                                      const BasePoint& sensor, double reach);

/// Clears the surface normal (MatchPoint::nx, ny) of the match and likelihood points of `scan`
/// within `reach` metres of its sensor: they are scored by their whole distance.
void ForgetNormalsWithin(double reach, PreparedScan* scan);

/// Keeps the match and likelihood points of `scan` that lie within `reach` metres of its sensor,
/// or that land, with the base at `reference` (map frame), within one cell of the mean hit
/// position of an obstacle cell of `map` (IsObstacle with `threshold`, log-odds). The map beams
/// stay. The same set is then scored at every candidate pose of every particle. (The overload
/// below with no old map, no views and no end-of-range band.)
void KeepReachableReturns(const TiledGrid& map, float threshold, const Pose2& reference,
                          double reach, PreparedScan* scan);

/// As KeepReachableReturns, but a return beyond `reach` counts only where it lands within one cell
/// of an obstacle of `map` and, when it lies beyond `edge` metres of the sensor too (>= reach: the
/// band at the end of the sensor's range, where the last scans' walls end), besides, `old_map`
/// (when not null) has an obstacle in the matcher's 3 x 3 window around it (a wall mapped before;
/// the window allows for the particle `old_map` came from) or a view of `views` saw it (Sees with
/// `margin`).
void KeepReachableReturns(const TiledGrid* old_map, const TiledGrid& map,
                          const std::vector<ScanView>& views, double margin, float threshold,
                          const Pose2& reference, double reach, double edge, PreparedScan* scan);

}  // namespace testbed::slam
