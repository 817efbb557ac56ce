// Surface normals of a scan's returns, from their neighbours along the scan: where a return lies
// on a straight stretch of surface (a wall), the matcher can score it by its distance across that
// surface alone (MatcherOptions::along_weight), which a shift along the wall does not change.
#pragma once

#include <vector>

#include "slam/prepared_scan.hpp"

namespace testbed::slam {

/// Which sides of a return its stretch of surface may end at the sensor's range, not at an edge:
/// the beam next to it in that direction saw nothing within the usable range.
enum OpenEnd : unsigned char { kClosed = 0, kOpenBefore = 1, kOpenAfter = 2 };

/// Sets (nx, ny) of each of `points` (returns in beam order, base frame) to the unit normal of the
/// line fitted to it and its neighbours within `radius` (metres) along the scan, when that
/// stretch is straight: at least two neighbours each side (one side may have none where
/// `open_ends` says the surface runs on past the sensor's range there, as a wall seen to the
/// end of the range does; at least three neighbours then), no gap between consecutive returns
/// wider than radius / 2 (an occlusion edge), and a spread across the line at most `aspect` of
/// the spread along it. Elsewhere (a corner, the edge of a door frame, a chair leg, a pillar,
/// sparse far returns) the normal stays (0, 0): no surface to slide along, the return keeps its
/// full distance. `open_ends` is empty (every end closed) or one entry per point.
void EstimateNormals(double radius, double aspect, const std::vector<unsigned char>& open_ends,
                     std::vector<MatchPoint>* points);

}  // namespace testbed::slam
