// Scoring an estimated trajectory against ground truth: association, SE(2) alignment (closed-form
// least squares), absolute trajectory error (ATE) and relative errors between consecutive poses.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "slam/pose2.hpp"
#include "slam/sensor_data.hpp"

namespace testbed::slam {

/// Pairs (ground-truth index, estimate index), in the estimate's order.
using PoseAssociation = std::vector<std::pair<std::size_t, std::size_t>>;

/// i <-> i. Returns false with `*error` if the sizes differ.
bool AssociateByIndex(const std::vector<StampedPose>& ground_truth,
                      const std::vector<StampedPose>& estimate, PoseAssociation* pairs,
                      std::string* error);

/// Each estimate pose <-> the ground-truth pose nearest in time, if within `max_dt_ns`; estimate
/// poses with none are left out. Returns false with `*error` if no pose could be associated.
bool AssociateByStamp(const std::vector<StampedPose>& ground_truth,
                      const std::vector<StampedPose>& estimate, std::int64_t max_dt_ns,
                      PoseAssociation* pairs, std::string* error);

/// The rigid motion T minimising sum_i |T * p_est,i - p_gt,i|^2 over the positions (closed form:
/// the 2-D Kabsch/Umeyama solution without scale). T maps the estimate's frame into the ground
/// truth's.
Pose2 AlignSE2(const std::vector<Pose2>& ground_truth, const std::vector<Pose2>& estimate);

struct TrajectoryErrors {
  std::size_t pairs = 0;
  Pose2 alignment;                ///< T of AlignSE2 (estimate frame -> ground-truth frame)
  double ate_rmse_m = 0.0;        ///< sqrt(mean |T * p_est - p_gt|^2), metres
  double ate_max_m = 0.0;         ///< max |T * p_est - p_gt|, metres
  double ate_rot_rmse_deg = 0.0;  ///< RMS of the heading error after alignment, degrees
  /// Relative errors between consecutive associated poses: E = (g_i^-1 g_i+1)^-1 (e_i^-1 e_i+1);
  /// |translation of E| in metres, |rotation of E| in degrees; mean and population standard
  /// deviation over the pairs - 1 steps (independent of the alignment).
  double rel_trans_mean_m = 0.0;
  double rel_trans_std_m = 0.0;
  double rel_rot_mean_deg = 0.0;
  double rel_rot_std_deg = 0.0;
  /// How far the estimate's steps go along the true direction of travel, as a fraction of the
  /// true distance: sum_i (t_e,i . t_g,i / |t_g,i| - |t_g,i|) / sum_i |t_g,i|, t the translation of
  /// each step (e_i^-1 e_i+1, g_i^-1 g_i+1), over the steps whose true translation is at least
  /// kMinAlongTrackStep. Negative: the estimate's steps come out short (a scan matcher pulled back
  /// onto the mapped part of a scene, wheels reading long); 0 when no step qualifies.
  double along_track_scale_error = 0.0;
};

/// Metres: shorter true steps have no direction of travel to measure along_track_scale_error by.
constexpr double kMinAlongTrackStep = 0.01;

/// Aligns and scores the associated poses. Returns false with `*error` with fewer than 2 pairs.
bool EvaluateTrajectory(const std::vector<StampedPose>& ground_truth,
                        const std::vector<StampedPose>& estimate, const PoseAssociation& pairs,
                        TrajectoryErrors* errors, std::string* error);

}  // namespace testbed::slam
