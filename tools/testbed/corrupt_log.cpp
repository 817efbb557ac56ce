#include "tools/testbed/corrupt_log.hpp"

#include <cmath>
#include <limits>
#include <random>

namespace testbed::cli {

MotionDecomposition Decompose(const slam::Pose2& a, const slam::Pose2& b,
                              double min_trans_for_rot1) {
  MotionDecomposition m;
  const double dx = b.x - a.x, dy = b.y - a.y;
  m.trans = std::hypot(dx, dy);
  m.rot1 = m.trans < min_trans_for_rot1 ? 0.0 : slam::NormalizeAngle(std::atan2(dy, dx) - a.theta);
  m.rot2 = slam::NormalizeAngle(b.theta - a.theta - m.rot1);
  return m;
}

slam::Pose2 ApplyMotion(const slam::Pose2& a, const MotionDecomposition& m) {
  const double heading = a.theta + m.rot1;
  return {a.x + m.trans * std::cos(heading), a.y + m.trans * std::sin(heading),
          slam::NormalizeAngle(heading + m.rot2)};
}

std::vector<slam::Pose2> CorruptOdometry(const std::vector<slam::Pose2>& truth,
                                         const CorruptOptions& o, std::uint64_t seed) {
  std::vector<slam::Pose2> odometry;
  if (truth.empty()) return odometry;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  odometry.push_back(truth[0]);
  for (std::size_t k = 1; k < truth.size(); ++k) {
    const MotionDecomposition m = Decompose(truth[k - 1], truth[k], o.min_trans_for_rot1);
    const double r1 = std::fabs(m.rot1), r2 = std::fabs(m.rot2);
    const double s_rot1 = o.a1 * r1 + o.a2 * m.trans;
    const double s_trans = o.a3 * m.trans + o.a4 * (r1 + r2);
    const double s_rot2 = o.a1 * r2 + o.a2 * m.trans;
    // Draw all three every step (fixed order) so the stream does not depend on the motion.
    const double n_rot1 = normal(rng), n_trans = normal(rng), n_rot2 = normal(rng);
    MotionDecomposition noisy;
    noisy.rot1 = (m.rot1 + s_rot1 * n_rot1) * o.rot_scale;
    noisy.trans = (m.trans + s_trans * n_trans) * o.trans_scale;
    noisy.rot2 = (m.rot2 + s_rot2 * n_rot2) * o.rot_scale;
    odometry.push_back(ApplyMotion(odometry.back(), noisy));
  }
  return odometry;
}

std::vector<std::size_t> KeptScans(const std::vector<slam::Pose2>& truth,
                                   const ScanSpacing& spacing) {
  std::vector<std::size_t> kept;
  const bool by_motion = spacing.min_distance > 0.0 || spacing.min_angle > 0.0;
  double travelled = 0.0, turned = 0.0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    if (i > 0) {
      // Motion summed scan by scan (as an update policy sees it), not the chord to the last kept.
      const slam::Pose2 step = slam::Between(truth[i - 1], truth[i]);
      travelled += std::hypot(step.x, step.y);
      turned += std::fabs(step.theta);
    }
    if (i % static_cast<std::size_t>(spacing.every) != 0) continue;
    const bool moved = (spacing.min_distance > 0.0 && travelled >= spacing.min_distance) ||
                       (spacing.min_angle > 0.0 && turned >= spacing.min_angle);
    if (i == 0 || !by_motion || moved) {
      kept.push_back(i);
      travelled = turned = 0.0;
    }
  }
  return kept;
}

slam::LaserScan CropScan(const slam::LaserScan& scan, double fov, double max_range) {
  slam::LaserScan out = scan;
  out.ranges.clear();
  out.range_max = max_range;
  bool first = true;
  // A beam exactly on the edge is kept: the tolerance absorbs the rounding of angle_min + i * inc.
  const double half = 0.5 * fov + 1e-9;
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    const double angle = scan.angle_min + static_cast<double>(i) * scan.angle_increment;
    if (std::fabs(angle) > half) continue;
    if (first) {
      out.angle_min = angle;
      first = false;
    }
    const float r = scan.ranges[i];
    out.ranges.push_back(r >= max_range ? std::numeric_limits<float>::infinity() : r);
  }
  return out;
}

}  // namespace testbed::cli
