// RbpfSlam::AddLoopObservation: a verified loop weighs the particles by how well their own paths
// explain it (docs/LOOP_CLOSURE.md, eq. (L1)-(L4)).
#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>

#include "slam/rbpf_impl.hpp"

namespace testbed::slam {
namespace {

// The pose a path held at the scan stamped `stamp`, or false when the path never had it.
bool PoseAt(const PathNode* leaf, std::int64_t stamp, Pose2* pose) {
  for (const PathNode* n = leaf; n != nullptr; n = n->parent.get()) {
    if (n->pose.stamp_ns == stamp) {
      *pose = n->pose.pose;
      return true;
    }
  }
  return false;
}

}  // namespace

LoopOutcome RbpfSlam::Impl::ApplyLoop(const LoopObservation& z) {
  LoopOutcome out;
  out.n_eff_before = out.n_eff_after = n_eff;
  if (!options.loop_closure) return out;  // kDisabled
  const Eigen::LLT<Eigen::Matrix3d> llt(z.covariance);
  if (!z.covariance.allFinite() || llt.info() != Eigen::Success ||
      !(std::isfinite(z.relative.x) && std::isfinite(z.relative.y) &&
        std::isfinite(z.relative.theta))) {
    out.status = LoopOutcome::Status::kBadCovariance;
    return out;
  }
  const Eigen::Matrix3d information = llt.solve(Eigen::Matrix3d::Identity());
  out.status = LoopOutcome::Status::kUnknownScan;
  if (!initialised || particles.empty() || particles[0].path->pose.stamp_ns != z.to_stamp_ns)
    return out;
  // Eq. (L1)-(L2) per particle: its own path's relative pose against the observed one.
  std::vector<double> d2(particles.size());
  for (std::size_t i = 0; i < particles.size(); ++i) {
    Pose2 from;
    if (!PoseAt(particles[i].path.get(), z.from_stamp_ns, &from)) return out;
    d2[i] = LoopMahalanobisSq(from, particles[i].pose, z.relative, information);
  }
  const double gate = options.loop_gate_chi2;
  out.min_mahalanobis_sq = *std::min_element(d2.begin(), d2.end());
  out.consistent_particles =
      static_cast<int>(std::count_if(d2.begin(), d2.end(), [gate](double v) { return v <= gate; }));
  if (out.min_mahalanobis_sq > gate) {  // eq. (L3): no hypothesis explains it
    out.status = LoopOutcome::Status::kInconsistent;
    return out;
  }
  // Eq. (L4): w_i <- w_i exp(-min(d2_i, gate) / 2), normalised (eq. (18)); beyond the gate every
  // particle gets the same factor, so a false loop that one particle happens to explain cannot
  // erase all others by more than exp(-gate / 2).
  for (std::size_t i = 0; i < particles.size(); ++i)
    particles[i].log_weight += -0.5 * std::min(d2[i], gate);
  Normalise();
  out.n_eff_after = n_eff;
  // Slot n + 1 of this update's streams (n is the update's resampling, 0..n-1 the particles).
  out.resampled = ResampleIfNeeded(particles.size() + 1);
  out.status = LoopOutcome::Status::kAccepted;
  return out;
}

LoopOutcome RbpfSlam::AddLoopObservation(const LoopObservation& observation) {
  return impl_->ApplyLoop(observation);
}

}  // namespace testbed::slam
