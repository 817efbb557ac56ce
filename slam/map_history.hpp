// The best particle's map as it was some travel ago (RbpfOptions::match.within_reach, key
// match_within_reach): where the reach rule judges the returns beyond the reach.
//
// A return beyond the reach is kept when it lands on a wall the map already holds: a place seen
// before. On the map as it is now, a wall the last scans only just mapped counts too, and a
// return up to a cell past that wall's mapped end lands "on" it. Each such return pulls the pose
// back onto the wall, and along a corridor, where the walls fix nothing along the path, a few of
// them decide the match: with perfect odometry and depth, and the motion prior off, the simulated
// corridor's path came out 14 % short. On the map as it was before the robot's last max-range of
// travel, the walls ahead of the robot were not mapped yet, and a revisited place was. The walls
// the scans since then mapped count where one of them saw the return well inside its range and
// field of view (slam/reachable_returns.hpp, ScanView): not at the end of what it reached. Only
// in the band at the end of the sensor's range: nearer, a return beyond the reach lies well inside
// what the scans could see (the reach is short because they saw little), and the live map decides.
#pragma once

#include <deque>

#include "slam/tiled_grid.hpp"

namespace testbed::slam {

class MapHistory {
 public:
  /// Lag and spacing in metres of travel (lag > 0, spacing > 0): At() gives a map at least `lag`
  /// old; Add() keeps one map each `spacing`, so the one given is at most lag + spacing old.
  MapHistory(double lag, double spacing) : lag_(lag), spacing_(spacing) {}

  /// Records `map` as it is after `travel` metres (the distance travelled from the first scan,
  /// non-decreasing across calls), unless the last map kept is less than `spacing` older. The
  /// copy shares the map's tiles (copy-on-write): a tile written later is copied once.
  void Add(double travel, const TiledGrid& map);

  /// The newest map kept at least `lag` before `travel` (metres travelled now), or nullptr when
  /// none is that old (the robot has not travelled `lag` yet). Older maps are dropped.
  const TiledGrid* At(double travel);

  /// Drops every map (the maps were rebuilt at other poses: a loop's correction).
  void Clear() { maps_.clear(); }

  int size() const { return static_cast<int>(maps_.size()); }
  double lag() const { return lag_; }
  double spacing() const { return spacing_; }

 private:
  struct Entry {
    double travel;
    TiledGrid map;
  };
  double lag_;
  double spacing_;
  std::deque<Entry> maps_;  // oldest first, travel increasing
};

}  // namespace testbed::slam
