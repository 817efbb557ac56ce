#include "slam/trajectory_eval.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace testbed::slam {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

// Mean and population standard deviation.
void MeanStd(const std::vector<double>& v, double* mean, double* std_dev) {
  *mean = *std_dev = 0.0;
  if (v.empty()) return;
  *mean = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
  double ss = 0.0;
  for (const double x : v) ss += (x - *mean) * (x - *mean);
  *std_dev = std::sqrt(ss / static_cast<double>(v.size()));
}

}  // namespace

bool AssociateByIndex(const std::vector<StampedPose>& ground_truth,
                      const std::vector<StampedPose>& estimate, PoseAssociation* pairs,
                      std::string* error) {
  if (ground_truth.size() != estimate.size()) {
    *error = "association by index needs as many estimate poses as ground-truth poses (" +
             std::to_string(estimate.size()) + " vs " + std::to_string(ground_truth.size()) + ")";
    return false;
  }
  pairs->clear();
  for (std::size_t i = 0; i < estimate.size(); ++i) pairs->emplace_back(i, i);
  return true;
}

bool AssociateByStamp(const std::vector<StampedPose>& ground_truth,
                      const std::vector<StampedPose>& estimate, std::int64_t max_dt_ns,
                      PoseAssociation* pairs, std::string* error) {
  // Ground-truth indices sorted by stamp, for a binary search per estimate pose.
  std::vector<std::size_t> order(ground_truth.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return ground_truth[a].stamp_ns < ground_truth[b].stamp_ns;
  });
  pairs->clear();
  for (std::size_t e = 0; e < estimate.size(); ++e) {
    const std::int64_t t = estimate[e].stamp_ns;
    const auto it = std::lower_bound(
        order.begin(), order.end(), t,
        [&](std::size_t g, std::int64_t s) { return ground_truth[g].stamp_ns < s; });
    std::size_t best = ground_truth.size();
    std::int64_t best_dt = max_dt_ns;
    for (auto c = (it == order.begin() ? it : it - 1); c != order.end() && c <= it; ++c) {
      const std::int64_t dt = std::llabs(ground_truth[*c].stamp_ns - t);
      if (dt <= best_dt) {
        // Ties keep the earlier candidate (the one before `it`), deterministically.
        if (best == ground_truth.size() || dt < best_dt) best = *c;
        best_dt = dt;
      }
    }
    if (best != ground_truth.size()) pairs->emplace_back(best, e);
  }
  if (pairs->empty()) {
    *error = "no estimate pose has a ground-truth pose within " +
             std::to_string(static_cast<double>(max_dt_ns) * 1e-9) + " s";
    return false;
  }
  return true;
}

Pose2 AlignSE2(const std::vector<Pose2>& ground_truth, const std::vector<Pose2>& estimate) {
  const std::size_t n = std::min(ground_truth.size(), estimate.size());
  if (n == 0) return {};
  double gx = 0, gy = 0, ex = 0, ey = 0;
  for (std::size_t i = 0; i < n; ++i) {
    gx += ground_truth[i].x;
    gy += ground_truth[i].y;
    ex += estimate[i].x;
    ey += estimate[i].y;
  }
  gx /= n, gy /= n, ex /= n, ey /= n;
  // Minimising sum |R(phi) e'_i - g'_i|^2 over phi (centred points) maximises
  // cos(phi) sum(e'.g') + sin(phi) sum(e' x g'): phi = atan2(sum cross, sum dot).
  double dot = 0, cross = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double ax = estimate[i].x - ex, ay = estimate[i].y - ey;
    const double bx = ground_truth[i].x - gx, by = ground_truth[i].y - gy;
    dot += ax * bx + ay * by;
    cross += ax * by - ay * bx;
  }
  const double phi = std::atan2(cross, dot);
  const double c = std::cos(phi), s = std::sin(phi);
  return {gx - (c * ex - s * ey), gy - (s * ex + c * ey), NormalizeAngle(phi)};
}

bool EvaluateTrajectory(const std::vector<StampedPose>& ground_truth,
                        const std::vector<StampedPose>& estimate, const PoseAssociation& pairs,
                        TrajectoryErrors* errors, std::string* error) {
  if (pairs.size() < 2) {
    *error = "need at least 2 associated poses to evaluate, got " + std::to_string(pairs.size());
    return false;
  }
  std::vector<Pose2> g, e;
  for (const auto& [gi, ei] : pairs) {
    if (gi >= ground_truth.size() || ei >= estimate.size()) {
      *error = "association refers to a pose out of range";
      return false;
    }
    g.push_back(ground_truth[gi].pose);
    e.push_back(estimate[ei].pose);
  }
  TrajectoryErrors r;
  r.pairs = pairs.size();
  r.alignment = AlignSE2(g, e);
  double sum_sq = 0, sum_rot_sq = 0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    const Pose2 aligned = Compose(r.alignment, e[i]);
    const double d2 =
        (aligned.x - g[i].x) * (aligned.x - g[i].x) + (aligned.y - g[i].y) * (aligned.y - g[i].y);
    sum_sq += d2;
    r.ate_max_m = std::max(r.ate_max_m, std::sqrt(d2));
    const double dtheta = NormalizeAngle(aligned.theta - g[i].theta);
    sum_rot_sq += dtheta * dtheta;
  }
  r.ate_rmse_m = std::sqrt(sum_sq / static_cast<double>(g.size()));
  r.ate_rot_rmse_deg = std::sqrt(sum_rot_sq / static_cast<double>(g.size())) * kRadToDeg;
  std::vector<double> trans, rot;
  double along = 0.0, travelled = 0.0;
  for (std::size_t i = 0; i + 1 < g.size(); ++i) {
    const Pose2 step_g = Between(g[i], g[i + 1]), step_e = Between(e[i], e[i + 1]);
    const Pose2 err = Between(step_g, step_e);
    trans.push_back(std::hypot(err.x, err.y));
    rot.push_back(std::fabs(err.theta) * kRadToDeg);
    const double length = std::hypot(step_g.x, step_g.y);
    if (length >= kMinAlongTrackStep) {
      along += (step_e.x * step_g.x + step_e.y * step_g.y) / length - length;
      travelled += length;
    }
  }
  r.along_track_scale_error = travelled > 0.0 ? along / travelled : 0.0;
  MeanStd(trans, &r.rel_trans_mean_m, &r.rel_trans_std_m);
  MeanStd(rot, &r.rel_rot_mean_deg, &r.rel_rot_std_deg);
  *errors = r;
  return true;
}

}  // namespace testbed::slam
