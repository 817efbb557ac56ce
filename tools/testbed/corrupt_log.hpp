// Benchmark cases from corrected CARMEN logs (/work/shared/datasets/README.md, "The real-scan
// benchmark"): corrupt the relative motion between consecutive ground-truth poses with seeded
// Gaussian noise and a systematic error, integrate it into odometry; optionally crop scans to a
// depth camera's field of view and range.
#pragma once

#include <cstdint>
#include <vector>

#include "slam/pose2.hpp"
#include "slam/sensor_data.hpp"

namespace testbed::cli {

/// Where the noise enters the step between two scans.
enum class NoiseModel {
  /// The datasets README's generator: noise on the (rot1, trans, rot2) decomposition,
  ///   sigma_rot   = a1 * |rot| + a2 * trans          (rot1 and rot2 each)
  ///   sigma_trans = a3 * trans + a4 * (|rot1| + |rot2|).
  /// A turn on the spot over a few centimetres has a rot1 of up to pi, so its noise is large.
  kRot1TransRot2,
  /// OpenSLAM GMapping's own model (gridfastslam/motionmodel.cpp, drawFromMotion from two poses):
  /// noise on the step (dx, dy, dtheta) in the frame of the first pose, with a1..a4 in the roles
  /// of GMapping's stt, srt, srr, str,
  ///   sigma_x     = a3 * |dx| + a4 * |dtheta| + 0.3 * a3 * |dy|
  ///   sigma_y     = a3 * |dy| + a4 * |dtheta| + 0.3 * a3 * |dx|
  ///   sigma_theta = a1 * |dtheta| + a2 * sqrt(dx^2 + dy^2).
  /// The ROS slam_gmapping defaults are a1 = stt = 0.2, a2 = srt = 0.2, a3 = srr = 0.1,
  /// a4 = str = 0.1 in this form.
  kGmapping,
};

struct CorruptOptions {
  NoiseModel model = NoiseModel::kRot1TransRot2;
  double a1 = 0.05;           ///< rad/rad
  double a2 = 0.02;           ///< rad/m
  double a3 = 0.05;           ///< m/m
  double a4 = 0.01;           ///< m/rad
  double trans_scale = 1.01;  ///< systematic: translation times this (wheel radius error)
  double rot_scale = 0.99;    ///< systematic: rotations times this (yaw scale error)
  /// Steps shorter than this (metres) have rot1 = 0 (all rotation in rot2): the heading of a chord
  /// of a millimetre is noise (ROS AMCL's odometry model uses the same 1 cm rule).
  double min_trans_for_rot1 = 0.01;
};

/// The relative motion from pose a to pose b as (rot1, trans, rot2): turn rot1, drive trans, turn
/// rot2.
struct MotionDecomposition {
  double rot1 = 0.0;   ///< radians
  double trans = 0.0;  ///< metres, >= 0
  double rot2 = 0.0;   ///< radians
};
MotionDecomposition Decompose(const slam::Pose2& a, const slam::Pose2& b,
                              double min_trans_for_rot1);
slam::Pose2 ApplyMotion(const slam::Pose2& a, const MotionDecomposition& m);

/// Corrupted odometry for the ground-truth path `truth`, starting at truth[0]. Deterministic for a
/// seed (std::mt19937_64 + std::normal_distribution; draws per step: rot1, trans, rot2, or for
/// kGmapping x, y, theta). The systematic factors scale the translation (trans; dx and dy) and the
/// rotations (rot1 and rot2; dtheta).
std::vector<slam::Pose2> CorruptOdometry(const std::vector<slam::Pose2>& truth,
                                         const CorruptOptions& options, std::uint64_t seed);

/// Which scans a case keeps: every `every`-th scan (1 = all), and of those only a scan after which
/// the ground truth has moved at least `min_distance` metres or turned `min_angle` radians since
/// the last kept one (0 and 0: no distance rule), summed over the steps between those scans: the
/// filter's own slam::UpdateGate, as GMapping's 1 m / 0.5 rad would thin a log. The first scan is
/// always kept.
struct ScanSpacing {
  int every = 1;
  double min_distance = 0.0;  ///< metres
  double min_angle = 0.0;     ///< radians
};

/// Indices into `truth` of the scans kept by `spacing`, increasing.
std::vector<std::size_t> KeptScans(const std::vector<slam::Pose2>& truth,
                                   const ScanSpacing& spacing);

/// Keeps the beams within +-fov/2 of the sensor's +x axis, and turns ranges >= max_range into
/// no return (+inf); range_max becomes max_range.
slam::LaserScan CropScan(const slam::LaserScan& scan, double fov, double max_range);

}  // namespace testbed::cli
