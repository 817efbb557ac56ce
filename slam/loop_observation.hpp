// A loop observation for the filter (docs/LOOP_CLOSURE.md, eq. (L1)-(L4)): "the pose at the scan
// stamped `to` lies at `relative` in the frame of the pose at the scan stamped `from`", with its
// covariance. Where it comes from (place recognition on color images, loop/) is none of slam's
// business: poses and covariances only.
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "slam/pose2.hpp"

namespace testbed::slam {

/// Loop observations, eq. (L1)-(L8) of docs/LOOP_CLOSURE.md (RbpfOptions::loop; keys
/// loop_closure, loop_gate_chi2, loop_correct_chi2).
struct LoopOptions {
  /// Use verified loops (weights, and path corrections when no particle explains them). Keeps
  /// every processed scan for the map rebuild a correction needs (a few hundred bytes each). Off
  /// by default: loops come from a color camera (the depth-camera profile turns it on).
  bool enabled = false;
  /// Eq. (L3): a loop is used when some particle explains it within this squared Mahalanobis
  /// distance (the chi-square 99.9 % quantile for 3 degrees of freedom), and no particle's weight
  /// falls by more than exp(-this / 2) for it (a false loop must not erase every hypothesis).
  double gate_chi2 = 16.27;
  /// Eq. (L6)-(L8): when the best particle, after the weights, is still this far from a loop
  /// (squared Mahalanobis distance; chi-square 95 % for 3 degrees of freedom), its path is
  /// corrected, once a second loop confirms (a particle set that shares one path cannot be
  /// re-weighted into the right place).
  double correct_chi2 = 7.81;
};

struct LoopObservation {
  std::int64_t from_stamp_ns = 0;  ///< an earlier processed scan's stamp
  std::int64_t to_stamp_ns = 0;    ///< the last processed scan's stamp
  Pose2 relative;  ///< z: the pose at `to` in the frame of the pose at `from` (m, m, rad)
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();  ///< S, of z's (x, y, theta)
};

/// What AddLoopObservation did with an observation.
struct LoopOutcome {
  enum class Status {
    kAccepted,       ///< some particle explains it: folded into the weights (eq. (L4))
    kDisabled,       ///< options.loop.enabled is false
    kUnknownScan,    ///< `to` is not the last processed scan, or `from` is not on every path
    kBadCovariance,  ///< S is not finite and positive definite
    /// No particle explains it, nor could the motion model over the path it closes (eq. (L6)):
    /// ignored.
    kImplausible,
    /// No particle explains it, the motion model could: held until a second loop confirms the
    /// same correction (a false loop rarely repeats consistently).
    kPending,
    /// Confirmed: the best particle's path corrected (eq. (L8)), its map rebuilt from the kept
    /// scans, and every particle restarted from it.
    kCorrected,
  };
  Status status = Status::kDisabled;
  double min_mahalanobis_sq = 0.0;   ///< eq. (L2), the smallest over the particles
  double path_mahalanobis_sq = 0.0;  ///< eq. (L6), for the best particle (none explains it only)
  int consistent_particles = 0;      ///< particles within the gate
  double n_eff_before = 0.0;         ///< eq. (19), before and after the loop's weights
  double n_eff_after = 0.0;
  bool resampled = false;  ///< Algorithm 1 ran after it
  /// The filter used the loop: weighed the particles with it or corrected the path.
  bool used() const { return status == Status::kAccepted || status == Status::kCorrected; }
};

/// Short name of a status ("accepted", "disabled", "unknown scan", ...).
const char* LoopStatusName(LoopOutcome::Status status);

/// Eq. (L1)-(L2): the squared Mahalanobis distance between the observed relative pose and the one
/// a particle's own path predicts, Between(from, to); `information` is S^-1. The heading's
/// innovation is wrapped to [-pi, pi).
double LoopMahalanobisSq(const Pose2& from, const Pose2& to, const Pose2& observed,
                         const Eigen::Matrix3d& information);

}  // namespace testbed::slam
