#include "slam/reachable_returns.hpp"

#include <cmath>

#include "slam/scan_matcher.hpp"

namespace testbed::slam {

void KeepReachableReturns(const TiledGrid& map, float threshold, const Pose2& reference,
                          double reach, PreparedScan* scan) {
  const double c = std::cos(reference.theta), s = std::sin(reference.theta);
  const BasePoint sensor = scan->sensor;
  KeepReturns(
      [&](const MatchPoint& p) {
        const double dx = p.x - sensor.x, dy = p.y - sensor.y;
        if (dx * dx + dy * dy <= reach * reach) return true;
        const double x = reference.x + c * p.x - s * p.y, y = reference.y + s * p.x + c * p.y;
        return NearestObstacleDistance2(map, x, y, threshold) <= 1.0f;  // cells^2
      },
      scan);
}

}  // namespace testbed::slam
