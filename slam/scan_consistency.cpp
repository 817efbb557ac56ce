#include "slam/scan_consistency.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "slam/map_update.hpp"
#include "slam/scan_matcher.hpp"
#include "slam/tiled_grid.hpp"

namespace testbed::slam {

ScanConsistency MeasureScanConsistency(const std::vector<LaserScan>& scans,
                                       const std::vector<std::vector<Pose2>>& trajectories,
                                       const ScanConsistencyOptions& options) {
  if (options.gap < 1 || options.stride < 1 || options.resolution <= 0.0 || options.sigma <= 0.0) {
    throw std::invalid_argument("scan consistency: gap, stride >= 1 and resolution, sigma > 0");
  }
  for (std::size_t t = 0; t < trajectories.size(); ++t) {
    if (trajectories[t].size() != scans.size()) {
      throw std::invalid_argument("scan consistency: trajectory " + std::to_string(t + 1) +
                                  " has " + std::to_string(trajectories[t].size()) + " poses for " +
                                  std::to_string(scans.size()) + " scans");
    }
  }
  MatcherOptions mo;
  mo.score_sigma = options.sigma;
  mo.refinements = 8;         // to about 0.2 mm and 0.2 mrad: the match is the reference here
  mo.max_evaluations = 2000;  // and there is no real-time budget
  MapOptions map;
  map.resolution = options.resolution;
  const ScanMatcher matcher(mo, map);
  const LogOddsUpdate log_odds;

  const std::size_t n_traj = trajectories.size();
  ScanConsistency out;
  std::vector<double> sum_t2(n_traj, 0.0), sum_r2(n_traj, 0.0);
  const auto gap = static_cast<std::size_t>(options.gap);
  if (n_traj == 0) return out;
  for (std::size_t i = 0; i + gap < scans.size(); i += static_cast<std::size_t>(options.stride)) {
    ++out.pairs_tried;
    // Scan i's grid in its own base frame; scan i + gap matched into it.
    TiledGrid grid(options.resolution);
    IntegrateScan(grid, Pose2{}, PrepareScan(scans[i], options.prepare), log_odds);
    const std::vector<MatchPoint> points =
        PrepareScan(scans[i + gap], options.prepare).match_points;
    if (points.empty()) continue;
    std::vector<Pose2> relative(n_traj);
    for (std::size_t t = 0; t < n_traj; ++t) {
      relative[t] = Between(trajectories[t][i], trajectories[t][i + gap]);
    }
    const Pose2 reference = matcher.Match(grid, relative[0], points, nullptr, 0.0).pose;
    // Only the first trajectory's start and its probes decide: a poor trajectory later in the
    // list must not drop the pairs where it is poor.
    const double l = options.probe_linear, a = options.probe_angular;
    bool determined = true;
    for (const Pose2& d : {Pose2{l, 0, 0}, Pose2{0, l, 0}, Pose2{0, 0, a}}) {
      const Pose2 s{relative[0].x + d.x, relative[0].y + d.y, relative[0].theta + d.theta};
      const Pose2 m = matcher.Match(grid, s, points, nullptr, 0.0).pose;
      determined = determined &&
                   std::hypot(m.x - reference.x, m.y - reference.y) <= options.agree_linear &&
                   std::abs(NormalizeAngle(m.theta - reference.theta)) <= options.agree_angular;
      if (!determined) break;
    }
    if (!determined) continue;
    ++out.pairs_used;
    for (std::size_t t = 0; t < n_traj; ++t) {
      const double dx = relative[t].x - reference.x, dy = relative[t].y - reference.y;
      const double dth = NormalizeAngle(relative[t].theta - reference.theta);
      sum_t2[t] += dx * dx + dy * dy;
      sum_r2[t] += dth * dth;
    }
  }
  for (std::size_t t = 0; t < n_traj; ++t) {
    const double n = out.pairs_used > 0 ? out.pairs_used : 1;
    out.rms_trans_m.push_back(std::sqrt(sum_t2[t] / n));
    out.rms_rot_deg.push_back(std::sqrt(sum_r2[t] / n) * 180.0 / M_PI);
  }
  return out;
}

}  // namespace testbed::slam
