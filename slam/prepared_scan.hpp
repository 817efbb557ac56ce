// A scan prepared once per update for all particles: beams classified by the inverse sensor model's
// rules (eq. (26)) and turned into points in the base frame, plus the subsets used for matching.
#pragma once

#include <utility>
#include <vector>

#include "slam/sensor_data.hpp"

namespace testbed::slam {

/// A point in the base frame, metres.
struct BasePoint {
  double x = 0.0;
  double y = 0.0;
};

/// A return used for matching: its end point and the beam's unit direction (sensor to end point),
/// both in the base frame. The direction finds the cell just before the return (GMapping's
/// free-cell check: a wall seen from its other side, or a cell inside clutter, does not match).
struct MatchPoint {
  double x = 0.0;   ///< metres
  double y = 0.0;   ///< metres
  double ux = 1.0;  ///< unit direction of the beam
  double uy = 0.0;
  /// Unit normal of the straight surface the return lies on (slam/scan_normals.hpp), base frame;
  /// (0, 0): none (not estimated, or no straight surface around the return).
  double nx = 0.0;
  double ny = 0.0;
};

/// One beam for the map update (eq. (26)): free cells from the sensor to `end`, and the cell at
/// `end` occupied when `hit`.
struct MapBeam {
  BasePoint end;     ///< base frame, metres: the return, or the clipped end of a free-only beam
  bool hit = false;  ///< true: obstacle at `end`; false: free space only (no return or clipped)
  /// A hit that landed in space the map held as free (slam/free_space_returns.hpp): the cell's l
  /// rises as for any return, but the cell is not marked hit.
  bool in_free_space = false;
};

/// Which beams of a scan the filter uses, and how far (RbpfOptions::scan).
struct PrepareOptions {
  double max_range = 80.0;  ///< metres: finite returns beyond are ignored
  /// Metres: longer beams and no-returns clear free space to here; at most max_range.
  double max_usable_range = 30.0;
  /// Metres: no-returns clear free space only this far (0 = max_usable_range). Indoors a
  /// no-return is as often glass, a dark surface or a specular reflection as open space, and
  /// clearing 30 m along it erases walls; 5 m is Cartographer's missing_data_ray_length.
  double no_return_range = 5.0;
  int match_beams = 180;       ///< returns used for matching, evenly spread (0 = all)
  int likelihood_beams = 180;  ///< returns used for the likelihood, evenly spread (0 = all)
  /// Metres: each return's surface normal is fitted over its neighbours within this distance along
  /// the scan (slam/scan_normals.hpp), for MatcherOptions::along_weight; 0 = no normals.
  double normal_radius = 0.0;
  /// A stretch counts as straight when its spread across the fitted line is at most this fraction
  /// of its spread along it.
  double normal_aspect = 0.2;
};

struct PreparedScan {
  BasePoint sensor;                           ///< sensor origin in the base frame, metres
  std::vector<MapBeam> map_beams;             ///< every beam that updates the map
  std::vector<MatchPoint> match_points;       ///< returns used by the scan matcher (eq. (11))
  std::vector<MatchPoint> likelihood_points;  ///< returns used by p(z | m, x) (eq. (13)-(15), (17))
};

/// Classifies the beams of `scan` (REP 117 values):
///   finite r in [range_min, min(range_max, max_usable_range)]: a return (hit);
///   finite r in (max_usable_range, max_range]: free space up to max_usable_range, no obstacle;
///   +inf (no return): free space up to max_usable_range, or no_return_range when that is set and
///   shorter, capped at the sensor's range_max; no obstacle;
///   finite r >= range_max (a sensor that reports its maximum instead of +inf) counts as +inf;
///   -inf, NaN, r < range_min, r > max_range: ignored.
PreparedScan PrepareScan(const LaserScan& scan, const PrepareOptions& options);

/// Keeps the match and likelihood points of `scan` for which `keep(point)` is true, in order; the
/// map beams stay.
template <typename Keep>
void KeepReturnsIf(Keep&& keep, PreparedScan* scan) {
  const auto filter = [&](std::vector<MatchPoint>* points) {
    std::vector<MatchPoint> kept;
    kept.reserve(points->size());
    for (const MatchPoint& p : *points) {
      if (keep(p)) kept.push_back(p);
    }
    *points = std::move(kept);
  };
  filter(&scan->match_points);
  filter(&scan->likelihood_points);
}

}  // namespace testbed::slam
