#include "slam/reachable_returns.hpp"

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "slam/scan_matcher.hpp"

namespace testbed::slam {
namespace {

// Whether a return lies within `reach` metres of the scan's sensor (base frame).
struct WithinReach {
  BasePoint sensor;
  double reach;
  bool operator()(const MatchPoint& p) const {
    const double dx = p.x - sensor.x, dy = p.y - sensor.y;
    return dx * dx + dy * dy <= reach * reach;
  }
};

}  // namespace

double FarthestReturn(const LaserScan& scan, double usable) {
  const double limit = scan.range_max > 0.0 ? std::min(usable, scan.range_max) : usable;
  double farthest = 0.0;
  for (float r : scan.ranges) {
    if (std::isfinite(r) && r >= scan.range_min && r <= limit)
      farthest = std::max(farthest, double{r});
  }
  return farthest;
}

void KeepReturnsWithin(double reach, PreparedScan* scan) {
  KeepReturnsIf(WithinReach{scan->sensor, reach}, scan);
}

void KeepReachableReturns(const TiledGrid& map, float threshold, const Pose2& reference,
                          double reach, PreparedScan* scan) {
  const double c = std::cos(reference.theta), s = std::sin(reference.theta);
  const WithinReach within{scan->sensor, reach};
  KeepReturnsIf(
      [&](const MatchPoint& p) {
        if (within(p)) return true;
        const double x = reference.x + c * p.x - s * p.y, y = reference.y + s * p.x + c * p.y;
        return NearestObstacleDistance2(map, x, y, threshold) <= 1.0f;  // cells^2
      },
      scan);
}

}  // namespace testbed::slam
