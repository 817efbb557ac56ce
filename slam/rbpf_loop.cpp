// RbpfSlam::AddLoopObservation: a verified loop weighs the particles by how well their own paths
// explain it, or, when none does but the motion model could, corrects the best path once a second
// loop confirms it (docs/LOOP_CLOSURE.md, eq. (L1)-(L8)).
#include <Eigen/Cholesky>
#include <algorithm>
#include <cassert>
#include <cmath>

#include "slam/loop_correction.hpp"
#include "slam/loop_pose_graph.hpp"
#include "slam/rbpf_impl.hpp"

namespace testbed::slam {
namespace {

// A pending loop older than this many processed scans no longer confirms a new one: consecutive
// keyframes are a few updates apart.
constexpr int kPendingLoopScans = 10;

// Index of the node stamped `stamp` on a path (oldest first), or -1.
int IndexOf(const std::vector<StampedPose>& path, std::int64_t stamp) {
  for (std::size_t j = path.size(); j-- > 0;)
    if (path[j].stamp_ns == stamp) return static_cast<int>(j);
  return -1;
}

bool PoseAt(const PathNode* leaf, std::int64_t stamp, Pose2* pose) {
  for (const PathNode* n = leaf; n != nullptr; n = n->parent.get()) {
    if (n->pose.stamp_ns == stamp) {
      *pose = n->pose.pose;
      return true;
    }
  }
  return false;
}

double MahalanobisSq(const Pose2& a, const Pose2& b, const Eigen::Matrix3d& covariance) {
  const Eigen::Vector3d e(a.x - b.x, a.y - b.y, NormalizeAngle(a.theta - b.theta));
  return e.dot(covariance.ldlt().solve(e));
}

}  // namespace

LoopOutcome RbpfSlam::Impl::ApplyLoop(const LoopObservation& z) {
  LoopOutcome out;
  out.n_eff_before = out.n_eff_after = n_eff;
  if (!options.loop.enabled) return out;  // kDisabled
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
  const double gate = options.loop.gate_chi2;
  out.min_mahalanobis_sq = *std::min_element(d2.begin(), d2.end());
  out.consistent_particles =
      static_cast<int>(std::count_if(d2.begin(), d2.end(), [gate](double v) { return v <= gate; }));
  // No particle explains it, or the best one (after the weights) still lies far from it: its
  // path, not only its weight, is wrong there; correct it once a second loop confirms.
  if (out.min_mahalanobis_sq > gate || WeighByLoop(d2, &out) > options.loop.correct_chi2)
    CorrectByLoop(z, &out);
  return out;
}

double RbpfSlam::Impl::WeighByLoop(const std::vector<double>& d2, LoopOutcome* out) {
  // Eq. (L4): w_i <- w_i exp(-min(d2_i, gate) / 2), normalised (eq. (18)); beyond the gate every
  // particle gets the same factor, so a false loop that one particle happens to explain cannot
  // erase all others by more than exp(-gate / 2).
  const double gate = options.loop.gate_chi2;
  for (std::size_t i = 0; i < particles.size(); ++i)
    particles[i].log_weight += -0.5 * std::min(d2[i], gate);
  Normalise();
  // The best particle's distance, before resampling reorders the particles (its copies keep it).
  const double best_d2 = d2[static_cast<std::size_t>(best)];
  out->n_eff_after = n_eff;
  // Slot n + 1 of the streams of update_index (already the next update's: slot n is its
  // resampling, 0..n-1 its particles, so n + 1 is free).
  out->resampled = ResampleIfNeeded(particles.size() + 1);
  out->status = LoopOutcome::Status::kAccepted;
  return best_d2;
}

void RbpfSlam::Impl::CorrectByLoop(const LoopObservation& z, LoopOutcome* out) {
  const std::vector<StampedPose> path =
      PathToRoot(particles[static_cast<std::size_t>(best)].path.get());
  const int from = IndexOf(path, z.from_stamp_ns);
  assert(from >= 0);  // ApplyLoop found it on every path
  const Pose2& now = path.back().pose;
  // Eq. (L6): the loop against the best path, with the motion model's uncertainty of the stretch
  // it closes added to S.
  const Eigen::Matrix3d path_cov =
      PathRelativeCovariance(path, static_cast<std::size_t>(from), motion);
  const Eigen::Matrix3d both = path_cov + z.covariance;
  const Pose2 predicted = Between(path[static_cast<std::size_t>(from)].pose, now);
  out->path_mahalanobis_sq = MahalanobisSq(z.relative, predicted, both);
  const bool weighed = out->status == LoopOutcome::Status::kAccepted;
  if (out->path_mahalanobis_sq > options.loop.gate_chi2) {
    if (!weighed) out->status = LoopOutcome::Status::kImplausible;
    return;
  }
  const Pose2 target = Compose(path[static_cast<std::size_t>(from)].pose, z.relative);
  const Eigen::Matrix3d& s = z.covariance;
  // Confirmed when a recent pending loop, carried along the best path to now, puts the pose where
  // this one does (within both loops' covariances).
  const PendingLoop& p = pending_loop;
  const bool confirmed = p.processed >= 0 && processed - p.processed <= kPendingLoopScans &&
                         MahalanobisSq(Compose(p.target, Between(p.pose, now)), target,
                                       p.covariance + s) <= options.loop.gate_chi2;
  if (!confirmed) {
    pending_loop = {processed, now, target, s};
    if (!weighed) out->status = LoopOutcome::Status::kPending;
    return;
  }
  // Eq. (L8): the closed stretch as a pose graph with the loop as one more edge.
  RestartFromPath(OptimiseLoopPath(path, static_cast<std::size_t>(from), z.relative, s, motion));
  pending_loop.processed = -1;
  out->n_eff_after = n_eff;
  out->resampled = true;
  out->status = LoopOutcome::Status::kCorrected;
}

void RbpfSlam::Impl::RestartFromPath(const std::vector<StampedPose>& path) {
  // Eq. (L8)'s path with the map rebuilt from the kept scans (eq. (21)-(26) at the new poses); the
  // path holds one pose per processed scan, as kept_scans does.
  assert(path.size() == kept_scans.size());
  // The reach rule's maps are rebuilt along the new path too (slam/map_history.hpp): the ones of
  // the last lag + spacing of the path's length, at the travel they were mapped at.
  std::vector<double> along(path.size(), 0.0);
  for (std::size_t j = 1; j < path.size(); ++j) {
    const Pose2& a = path[j - 1].pose;
    const Pose2& b = path[j].pose;
    along[j] = along[j - 1] + std::hypot(b.x - a.x, b.y - a.y);
  }
  reach_history.Clear();
  recent_views.clear();
  const double recent = reach_history.lag() + reach_history.spacing();
  Particle p(options.map.resolution);
  for (std::size_t j = 0; j < path.size(); ++j) {
    IntegrateScan(p.map, path[j].pose, PrepareScan(kept_scans[j], options.scan),
                  options.map.log_odds);
    p.path = std::make_shared<PathNode>(path[j], std::move(p.path));
    const double behind = along.back() - along[j];
    if (options.match.within_reach && options.match.reach_history && behind <= recent) {
      reach_history.Add(travel - behind, p.map);
      recent_views.push_back(
          {travel - behind, ViewOf(kept_scans[j], path[j].pose, options.scan.max_usable_range)});
    }
  }
  p.pose = path.back().pose;
  const double n = static_cast<double>(particles.size());
  p.log_weight = -std::log(n);
  particles.assign(particles.size(), p);  // copies share the map's tiles
  weights.assign(particles.size(), 1.0 / n);
  n_eff = n;
  best = 0;
  ++resamplings;
}

LoopOutcome RbpfSlam::AddLoopObservation(const LoopObservation& observation) {
  return impl_->ApplyLoop(observation);
}

}  // namespace testbed::slam
