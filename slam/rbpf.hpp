// Rao-Blackwellized particle filter SLAM (docs/METHOD.md, eq. (10)-(26), Algorithm 1): the
// library's entry point. Feed it one scan with the odometry reading taken at the scan's time; read
// the estimate, the best particle's path and its map.
//
// CONTRACT (shared with tools/ and hal/; the implementation may add members, not change these):
//   RbpfSlam slam(options, seed, threads);
//   bool updated = slam.AddScan(scan, odom);   // false when the scan was skipped (update
//   distances) slam.Estimate();        // eq. (20) weighted mean of the particles' current poses
//   slam.BestTrajectory();  // best particle's path, one pose per processed scan (stamp = scan
//   stamp) slam.BestMap();         // best particle's map as a probability grid
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "slam/loop_observation.hpp"
#include "slam/pose2.hpp"
#include "slam/rbpf_options.hpp"
#include "slam/sensor_data.hpp"
#include "slam/update_gate.hpp"

namespace testbed::slam {

/// A map rendered for output: occupancy probabilities, row-major, row 0 at the lowest y.
struct ProbabilityGrid {
  double resolution = 0.05;  ///< metres per cell
  double origin_x = 0.0;     ///< metres: world x of the lower-left corner of cell (0, 0)
  double origin_y = 0.0;     ///< metres
  int width = 0;             ///< cells along x
  int height = 0;            ///< cells along y
  /// p(occupied) in [0, 1] per cell (eq. (23)); a negative value marks a cell never observed.
  std::vector<float> probability;
};

/// What one filter update saw, to tell a healthy run from a lost one (testbed writes these per
/// update and summarises them in metrics.json).
struct UpdateReport {
  std::int64_t stamp_ns = 0;  ///< the scan's stamp
  double n_eff = 0.0;         ///< eq. (19) after the update, before any resampling, in [1, N]
  bool resampled = false;     ///< Algorithm 1 ran
  /// How far the best particle's new pose lies from its odometry prediction, in standard deviations
  /// of the motion model for the step (Mahalanobis distance): large values mean the scan and the
  /// odometry disagree (a slip, a bump, a wrong match).
  double odometry_disagreement_sigma = 0.0;
  /// The best particle's match score per return used, in [0, 1]: how much of the scan the map
  /// explains there.
  double match_score_fraction = 0.0;
  /// Weighted standard deviation of the particles' positions (metres) and headings (radians).
  double spread_xy = 0.0;
  double spread_theta = 0.0;
  int fallbacks = 0;  ///< particles that used the motion model (poor match) this update
  /// The wide search's fine score per return at its best pose, in [0, 1], and the moving average
  /// of the previous updates' it is judged against; both 0 when the search did not run.
  double search_score_fraction = 0.0;
  double search_score_average = 0.0;
  bool recovery_searched = false;        ///< the search scored too low: the whole-circle search ran
  double recovery_score_fraction = 0.0;  ///< that search's score per return (0 when it did not run)
  bool recovered = false;                ///< and its pose replaced the first search's
  /// The search scored below search.widen_ratio of the average in a window of the step's own
  /// sigmas: the widened search ran; and its pose replaced the first search's.
  bool widen_searched = false;
  bool widened = false;
  /// At every scan, the odometry reported no translation after a step that moved (a frozen
  /// encoder): the step was searched and proposed as a lost one (LostStepPrior).
  bool odometry_frozen = false;
  /// Returns that landed in seen free space (RbpfOptions::match.free_space_log_odds): not matched.
  int free_space_returns = 0;
  /// The odometry's scales as learnt so far (slam/odometry_calibration.hpp): the distance and turn
  /// the scan measures per unit the odometry reports, applied to its steps; 1 with calibration off.
  double translation_scale = 1.0;
  double rotation_scale = 1.0;
  /// rad/s: the heading's drift rate learnt (a gyro's bias; 0 without calibration.drift_sigma).
  double drift_rate = 0.0;
  /// The odometry's raw step of this update (before the calibration): metres along its direction
  /// of travel and radians of turn (rot1 + rot2).
  double odometry_trans = 0.0;
  double odometry_turn = 0.0;
  /// What the calibration took from the scan for this step: the scan's own estimate of the
  /// distance moved along the odometry's direction of travel (metres) and of the turn (radians),
  /// combined over the particles, with their information (1/m^2, 1/rad^2). Information 0: no
  /// evidence this update (calibration off, an update it does not trust, or a likelihood that is
  /// not quadratic there; slam/odometry_calibration.hpp). Against a ground truth's steps these
  /// show whether the scan's evidence is biased (tools/calibration-evidence).
  ScanStepEstimate scan_along;
  ScanStepEstimate scan_turn;
};

class RbpfSlam {
 public:
  /// `seed` derives one random stream per particle; `threads` >= 1 is the size of the worker pool.
  /// Results are bit-identical for the same seed whatever `threads` is.
  RbpfSlam(const RbpfOptions& options, std::uint64_t seed, int threads);
  ~RbpfSlam();
  RbpfSlam(const RbpfSlam&) = delete;
  RbpfSlam& operator=(const RbpfSlam&) = delete;

  /// Processes one scan with the odometry at the scan's time. The first call initialises the
  /// filter. Returns true if the filter was updated, false if the scan was skipped because the
  /// robot has not moved linear_update / angular_update since the last update (unless
  /// options.update.every_scan). Throws std::out_of_range when the odometry pose is not finite or
  /// lies beyond max_map_extent / 2 of the first scan's in x or y (nothing is changed then).
  bool AddScan(const LaserScan& scan, const OdometryReading& odom);
  /// Whether AddScan would process a scan with odometry pose `odometry` now (slam::UpdateGate):
  /// a caller may skip producing the ranges of the scans it would not.
  bool WouldUpdate(const Pose2& odometry) const;
  /// The update gate AddScan applies under `options`, before the first scan: a copy fed the same
  /// odometry tells in advance which scans the filter will process (hal::DeviceScanSource).
  static UpdateGate GateFor(const RbpfOptions& options);

  /// A verified loop (docs/LOOP_CLOSURE.md): weighs every particle by how well its own path
  /// explains `observation` (eq. (L1)-(L4)), then resamples when N_eff drops below the threshold.
  /// `to_stamp_ns` must be the last processed scan's stamp and `from_stamp_ns` an earlier one's;
  /// otherwise, or when no particle explains it within options.loop.gate_chi2, nothing changes.
  LoopOutcome AddLoopObservation(const LoopObservation& observation);

  /// Eq. (20): the weighted mean of the particles' current poses (map frame).
  Pose2 Estimate() const;

  /// The best (highest-weight) particle's whole path, one pose per processed scan, oldest first.
  std::vector<StampedPose> BestTrajectory() const;

  /// The best particle's map, cropped to the observed area.
  ProbabilityGrid BestMap() const;

  /// Effective sample size after the last update (eq. (19)).
  double EffectiveSampleSize() const;

  /// Number of scans that updated the filter so far.
  int ProcessedScans() const;

  /// The last update's report (all zero before the second scan).
  const UpdateReport& LastUpdate() const;

  /// Number of resampling steps so far.
  int Resamplings() const;

  /// Particle updates so far whose scan match scored below min_score (the motion model was the
  /// proposal instead of eq. (12)-(16)).
  long long MotionModelFallbacks() const;

  /// Memory held by the particles' maps: tiles referenced (summed over particles, what copying
  /// every map would cost) and distinct tiles (what copy-on-write stores), with the bytes of one
  /// tile.
  struct MapMemory {
    long long tile_references = 0;
    long long distinct_tiles = 0;
    long long tile_bytes = 0;
  };
  MapMemory MapMemoryUse() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace testbed::slam
