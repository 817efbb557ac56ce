#include "slam/reachable_returns.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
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

ScanView ViewOf(const LaserScan& scan, const Pose2& base, double usable) {
  ScanView v;
  v.sensor = Compose(base, scan.sensor_pose);
  v.angle_min = scan.angle_min;
  const std::size_t n = scan.ranges.size();
  v.angle_max = scan.angle_min + (n > 0 ? static_cast<double>(n - 1) : 0.0) * scan.angle_increment;
  v.reach = FarthestReturn(scan, usable);
  return v;
}

bool Sees(const ScanView& view, double x, double y, double margin) {
  const double dx = x - view.sensor.x, dy = y - view.sensor.y;
  const double r = std::hypot(dx, dy);
  if (r > view.reach - margin) return false;
  const double bearing = NormalizeAngle(std::atan2(dy, dx) - view.sensor.theta);
  const double inside = r > margin ? std::asin(margin / r) : M_PI;
  return bearing >= view.angle_min + inside && bearing <= view.angle_max - inside;
}

void KeepReachableReturns(const TiledGrid* old_map, const TiledGrid& map,
                          const std::vector<ScanView>& views, double margin, float threshold,
                          const Pose2& reference, double reach, double edge, PreparedScan* scan) {
  const double c = std::cos(reference.theta), s = std::sin(reference.theta);
  const WithinReach within{scan->sensor, reach};
  const WithinReach inside_edge{scan->sensor, edge};
  KeepReturnsIf(
      [&](const MatchPoint& p) {
        if (within(p)) return true;
        const double x = reference.x + c * p.x - s * p.y, y = reference.y + s * p.x + c * p.y;
        if (NearestObstacleDistance2(map, x, y, threshold) > 1.0f) return false;  // cells^2
        if (inside_edge(p)) return true;
        if (old_map && NearestObstacleDistance2(*old_map, x, y, threshold) < kNoMatch) return true;
        for (auto v = views.rbegin(); v != views.rend(); ++v) {
          if (Sees(*v, x, y, margin)) return true;
        }
        return false;
      },
      scan);
}

void KeepReturnsWithin(double reach, PreparedScan* scan) {
  KeepReturnsIf(WithinReach{scan->sensor, reach}, scan);
}

std::vector<MatchPoint> ReturnsWithin(const std::vector<MatchPoint>& points,
                                      const BasePoint& sensor, double reach) {
  const WithinReach within{sensor, reach};
  std::vector<MatchPoint> kept;
  for (const MatchPoint& p : points) {
    if (within(p)) kept.push_back(p);
  }
  return kept;
}

void ForgetNormalsWithin(double reach, PreparedScan* scan) {
  const WithinReach within{scan->sensor, reach};
  for (std::vector<MatchPoint>* points : {&scan->match_points, &scan->likelihood_points}) {
    for (MatchPoint& p : *points) {
      if (within(p)) p.nx = p.ny = 0.0;
    }
  }
}

void KeepReachableReturns(const TiledGrid& map, float threshold, const Pose2& reference,
                          double reach, PreparedScan* scan) {
  // No end-of-range band: every return beyond the reach is judged on the live map alone.
  KeepReachableReturns(nullptr, map, {}, 0.0, threshold, reference, reach,
                       std::numeric_limits<double>::infinity(), scan);
}

}  // namespace testbed::slam
