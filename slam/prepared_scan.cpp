#include "slam/prepared_scan.hpp"

#include <algorithm>
#include <cmath>

#include "slam/scan_normals.hpp"

namespace testbed::slam {

namespace {

// Picks at most `count` of `points`, evenly spread over the scan (0 = all).
std::vector<MatchPoint> Subsample(const std::vector<MatchPoint>& points, int count) {
  if (count <= 0 || static_cast<std::size_t>(count) >= points.size()) return points;
  std::vector<MatchPoint> out;
  out.reserve(static_cast<std::size_t>(count));
  const std::size_t n = points.size();
  for (std::size_t k = 0; k < static_cast<std::size_t>(count); ++k) {
    out.push_back(points[k * n / static_cast<std::size_t>(count)]);
  }
  return out;
}

}  // namespace

PreparedScan PrepareScan(const LaserScan& scan, const PrepareOptions& options) {
  PreparedScan out;
  const Pose2& s = scan.sensor_pose;
  out.sensor = {s.x, s.y};
  out.map_beams.reserve(scan.ranges.size());
  std::vector<MatchPoint> hits;
  hits.reserve(scan.ranges.size());
  const double cs = std::cos(s.theta), sn = std::sin(s.theta);
  double free_no_return = std::min(options.max_usable_range, scan.range_max);
  if (options.no_return_range > 0.0)
    free_no_return = std::min(free_no_return, options.no_return_range);
  // Per hit, whether the beam before or after it saw nothing within the usable range (its
  // surface may run on out of range there: slam/scan_normals.hpp).
  std::vector<unsigned char> open_ends;
  open_ends.reserve(scan.ranges.size());
  // What the beam before this one was: ignored, free space only (nothing within range), a hit.
  enum class Beam { kIgnored, kFree, kHit };
  Beam previous = Beam::kIgnored;
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    const double r = scan.ranges[i];
    const Beam before = previous;
    previous = Beam::kIgnored;
    double length = 0.0;
    bool hit = false;
    if (std::isnan(r) || r == -INFINITY) continue;
    if (r == INFINITY || r >= scan.range_max) {
      length = free_no_return;  // no return: free space only
    } else if (r < scan.range_min || r > options.max_range) {
      continue;
    } else if (r > options.max_usable_range) {
      length = options.max_usable_range;  // clipped: free only
    } else {
      length = r;
      hit = true;
    }
    previous = hit ? Beam::kHit : Beam::kFree;
    if (!hit && before == Beam::kHit) open_ends.back() |= kOpenAfter;
    if (length <= 0.0) continue;
    const double a = scan.angle_min + static_cast<double>(i) * scan.angle_increment;
    const double ca = std::cos(a), sa = std::sin(a);
    const double lx = length * ca, ly = length * sa;
    const BasePoint end{s.x + cs * lx - sn * ly, s.y + sn * lx + cs * ly};
    out.map_beams.push_back({end, hit});
    if (hit) {
      hits.push_back({end.x, end.y, cs * ca - sn * sa, sn * ca + cs * sa});
      open_ends.push_back(before == Beam::kFree ? kOpenBefore : kClosed);
    }
  }
  if (options.normal_radius > 0.0)
    EstimateNormals(options.normal_radius, options.normal_aspect, open_ends, &hits);
  out.match_points = Subsample(hits, options.match_beams);
  out.likelihood_points = Subsample(hits, options.likelihood_beams);
  return out;
}

}  // namespace testbed::slam
