#include "loop/rigid_transform_2d.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace testbed::loop {
namespace {

double WrapAngle(double a) {
  a = std::fmod(a + M_PI, 2.0 * M_PI);
  if (a < 0.0) a += 2.0 * M_PI;
  return a - M_PI;
}

// SplitMix64 (Steele, Lea, Flood 2014): the sampler's own stream, no global generator.
std::uint64_t NextRandom(std::uint64_t* state) {
  std::uint64_t z = (*state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

Eigen::Vector2d Apply(const Rigid2& t, const Eigen::Vector3d& q) {
  const double c = std::cos(t.theta), s = std::sin(t.theta);
  return {c * q.x() - s * q.y() + t.x, s * q.x() + c * q.y() + t.y};
}

double PlanarResidual(const Rigid2& t, const PointMatch& m) {
  return (m.p.head<2>() - Apply(t, m.q)).norm();
}

std::vector<int> InliersOf(const std::vector<PointMatch>& matches, const Rigid2& t,
                           double max_distance) {
  std::vector<int> out;
  for (int i = 0; i < static_cast<int>(matches.size()); ++i) {
    if (PlanarResidual(t, matches[static_cast<std::size_t>(i)]) <= max_distance) out.push_back(i);
  }
  return out;
}

// sigma^2 (J^T J)^-1 with J_i = d(R q_i + t)/d(x, y, theta) = [I | (-(R q_i)_y, (R q_i)_x)^T].
Eigen::Matrix3d FitCovariance(const std::vector<PointMatch>& matches,
                              const std::vector<int>& inliers, const Rigid2& t, double* rms) {
  Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
  double sum_sq = 0.0;
  const double c = std::cos(t.theta), s = std::sin(t.theta);
  for (int i : inliers) {
    const PointMatch& m = matches[static_cast<std::size_t>(i)];
    const Eigen::Vector2d rq(c * m.q.x() - s * m.q.y(), s * m.q.x() + c * m.q.y());
    Eigen::Matrix<double, 2, 3> j;
    j << 1.0, 0.0, -rq.y(), 0.0, 1.0, rq.x();
    h += j.transpose() * j;
    sum_sq += (m.p.head<2>() - rq - Eigen::Vector2d(t.x, t.y)).squaredNorm();
  }
  const int n = static_cast<int>(inliers.size());
  *rms = n > 0 ? std::sqrt(sum_sq / n) : 0.0;
  const double dof = std::max(1, 2 * n - 3);  // 2n coordinates, 3 parameters
  return (sum_sq / dof) * h.inverse();
}

}  // namespace

bool FitRigid2(const std::vector<PointMatch>& matches, const std::vector<int>& indices,
               Rigid2* transform) {
  if (indices.size() < 2) return false;
  Eigen::Vector2d mean_q = Eigen::Vector2d::Zero(), mean_p = Eigen::Vector2d::Zero();
  for (int i : indices) {
    mean_q += matches[static_cast<std::size_t>(i)].q.head<2>();
    mean_p += matches[static_cast<std::size_t>(i)].p.head<2>();
  }
  mean_q /= static_cast<double>(indices.size());
  mean_p /= static_cast<double>(indices.size());
  // The rotation maximising sum p'_i . R q'_i over the centred points: atan2 of the summed cross
  // and dot products.
  double dot = 0.0, cross = 0.0;
  for (int i : indices) {
    const Eigen::Vector2d q = matches[static_cast<std::size_t>(i)].q.head<2>() - mean_q;
    const Eigen::Vector2d p = matches[static_cast<std::size_t>(i)].p.head<2>() - mean_p;
    dot += q.dot(p);
    cross += q.x() * p.y() - q.y() * p.x();
  }
  if (std::hypot(dot, cross) < 1e-12) return false;
  const double theta = std::atan2(cross, dot);
  const double c = std::cos(theta), s = std::sin(theta);
  transform->theta = WrapAngle(theta);
  transform->x = mean_p.x() - (c * mean_q.x() - s * mean_q.y());
  transform->y = mean_p.y() - (s * mean_q.x() + c * mean_q.y());
  return true;
}

RigidFit RansacRigid2(const std::vector<PointMatch>& matches, const RansacOptions& options) {
  RigidFit fit;
  const int n = static_cast<int>(matches.size());
  if (n < 2) return fit;
  std::uint64_t state = options.seed;
  std::vector<int> best;
  Rigid2 best_t;
  const double sep = options.min_sample_separation;
  for (int it = 0; it < options.iterations; ++it) {
    const int a = static_cast<int>(NextRandom(&state) % static_cast<std::uint64_t>(n));
    const int b = static_cast<int>(NextRandom(&state) % static_cast<std::uint64_t>(n));
    if (a == b) continue;
    const PointMatch& ma = matches[static_cast<std::size_t>(a)];
    const PointMatch& mb = matches[static_cast<std::size_t>(b)];
    const double dq = (ma.q.head<2>() - mb.q.head<2>()).norm();
    const double dp = (ma.p.head<2>() - mb.p.head<2>()).norm();
    // A rigid motion keeps distances: a pair that does not cannot hold two inliers.
    if (dq < sep || dp < sep || std::abs(dq - dp) > 2.0 * options.inlier_distance) continue;
    Rigid2 t;
    if (!FitRigid2(matches, {a, b}, &t)) continue;
    std::vector<int> inliers = InliersOf(matches, t, options.inlier_distance);
    if (inliers.size() > best.size()) {
      best = std::move(inliers);
      best_t = t;
    }
  }
  if (best.size() < 2) return fit;
  for (int round = 0; round < 5; ++round) {  // refit until the inlier set is stable
    Rigid2 t;
    if (!FitRigid2(matches, best, &t)) break;
    std::vector<int> inliers = InliersOf(matches, t, options.inlier_distance);
    best_t = t;
    if (inliers == best || inliers.size() < 2) break;
    best = std::move(inliers);
  }
  if (!FitRigid2(matches, best, &best_t)) return fit;  // the final set's own fit
  fit.ok = true;
  fit.transform = best_t;
  fit.inliers = best;
  fit.covariance = FitCovariance(matches, best, best_t, &fit.rms_m);
  return fit;
}

}  // namespace testbed::loop
