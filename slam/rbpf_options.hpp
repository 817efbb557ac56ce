// Options of the RBPF SLAM filter: one struct, documented defaults and units. Parsing from text
// (`--set key=value`, YAML) lives outside slam/; see slam/rbpf_options_fields.hpp for the key
// table.
#pragma once

#include <string>

namespace testbed::slam {

struct RbpfOptions {
  // --- filter ---
  int particles = 30;               ///< N, in [1, 10000]
  double resample_threshold = 0.5;  ///< resample when N_eff < threshold * N (eq. (19)), in [0, 1]
  // --- update policy ---
  double linear_update = 1.0;      ///< metres travelled before the next update (GMapping default)
  double angular_update = 0.5;     ///< radians turned before the next update (GMapping default)
  bool update_every_scan = false;  ///< ignore the two distances above and process every scan
  /// Metres: odometry poses must lie within +-max_map_extent / 2 of the first in x and y (the map's
  /// memory grows with its bounding box: a corrupt odometry jump of kilometres would take
  /// gigabytes); AddScan throws std::out_of_range beyond, and on a non-finite pose. A building is
  /// a few hundred metres.
  double max_map_extent = 1000.0;
  // --- odometry motion model, eq. (1)-(4). Standard deviations:
  //     sigma_rot = rot_from_rot |rot| + rot_from_trans |trans|,
  //     sigma_trans = trans_from_trans |trans| + trans_from_rot (|rot1| + |rot2|).
  //     The defaults are what ROS slam_gmapping's defaults (srr 0.1, srt 0.2, str 0.1, stt 0.2)
  //     do in GMapping's motion model (gridfastslam/motionmodel.cpp: heading noise stt |dtheta| +
  //     srt |d|, translation noise srr |d| + str |dtheta|): a deliberately wide model of real wheel
  //     odometry, which also absorbs laser-odometry latency in turns. ---
  double alpha_rot_from_rot = 0.2;        ///< rad/rad (GMapping's stt)
  double alpha_rot_from_trans = 0.2;      ///< rad/m (GMapping's srt as its code uses it)
  double alpha_trans_from_trans = 0.1;    ///< m/m (GMapping's srr)
  double alpha_trans_from_rot = 0.1;      ///< m/rad (GMapping's str as its code uses it)
  double motion_min_sigma_rot = 0.002;    ///< radians: floor of each rotation sigma
  double motion_min_sigma_trans = 0.005;  ///< metres: floor of the translation sigma
  // --- map, eq. (21)-(26) ---
  double resolution = 0.05;        ///< metres per cell, in [0.001, 10]
  double max_range = 80.0;         ///< metres: finite returns beyond are ignored
  double max_usable_range = 30.0;  ///< metres: longer beams and no-returns clear free space to here
  /// Metres: no-returns clear free space only this far (0 = max_usable_range). Indoors a
  /// no-return is as often glass, a dark surface or a specular reflection as open space, and
  /// clearing 30 m along it erases walls; 5 m is Cartographer's missing_data_ray_length.
  double no_return_range = 5.0;
  double log_odds_occupied = 0.85;  ///< delta_l of the end cell (eq. (24)), > 0
  double log_odds_free = -0.4;      ///< delta_l of the cells before it (eq. (24)), < 0
  double log_odds_clamp = 5.0;      ///< |l| is clamped to this, <= 15 (keeps the map adaptable)
  /// Matching treats a cell as an obstacle when it was hit at least once and its l is above this.
  /// Below 0 a wall stays an obstacle though beams crossed it more often than they hit it (at a
  /// grazing angle neighbouring beams cross its cells), as GMapping's hit-ratio test keeps it.
  /// Measured (tools/bench-replay --crop full, seeds 1-16, mean ATE in m, match_sigma 0.05) at
  /// 0, -2, -2.5, -3, -4: intel 0.074 0.066 0.063 0.068 0.067, aces 0.295 0.318 0.245 0.210 0.311.
  double occupied_log_odds = -2.5;
  // --- scan matching, eq. (11) ---
  double min_score = 0.0;  ///< [minimumScore] below this match score use the motion model;
                           ///< the score sums exp(-d^2/(2 match_sigma^2)) over match_beams
  int match_beams = 180;   ///< returns used for matching, evenly spread (0 = all)
  /// Metres: width of the per-return score. Measured (tools/bench-replay --crop full, mean ATE in
  /// m, seeds 1-16; freiburg-079 seeds 1-3) at 0.05 / 0.075: intel 0.063 / 0.059, aces 0.245 /
  /// 0.256, freiburg-079 0.072 / 0.070.
  double match_sigma = 0.075;
  bool match_front_check = false;    ///< a return matches a cell only if the cell before it along
                                     ///< the beam is not an obstacle (GMapping's free-cell check)
  double match_sigma_coarse = 0.0;   ///< metres: wider score for the sweep and the first
                                     ///< match_coarse_levels climb steps (0 = match_sigma only)
  int match_coarse_levels = 2;       ///< climb step sizes scored with match_sigma_coarse
  double match_step_linear = 0.05;   ///< metres: first hill-climbing step
  double match_step_angular = 0.05;  ///< radians: first hill-climbing step
  int match_refinements = 5;         ///< times the hill-climbing steps are halved
  double match_prior_weight = 0.0;   ///< weight of log p(x | x_(k-1), u) in the climb (0 = off)
  double match_sweep_below_trans = 0.1;   ///< metres: below, sweep headings as if rot1 were +-pi
  double match_sweep_max = 0.6;           ///< radians: widest heading sweep before the climb
  double match_sweep_prior_weight = 0.0;  ///< weight of log p(x | x_(k-1), u) in the sweep only
  /// Match and weigh with only the returns the scans before could have mapped (within the previous
  /// scan's farthest return, or an earlier one's, less the distance travelled since) or that land
  /// on a wall the best particle's map already holds at the pose the correlative search finds on
  /// the first kind alone (slam/reachable_returns.hpp). A return beyond
  /// lands where the map has no wall yet, and a pose that pulls it back onto the known part of the
  /// wall scores higher, so every update pulls the path short: with the 4 m virtual scan along the
  /// simulated corridor, 3.6 % of the distance with perfect odometry and depth. On in the
  /// depth-camera profile; off here (in its first form, with the scan's declared range as the
  /// reach, it changed little either way on the CARMEN lidar logs, docs/METHOD.md). The map still
  /// gets every return.
  bool match_within_reach = false;
  // --- wide-basin search before the climb (slam/correlative_search.hpp), once per update on the
  //     best particle's map; each particle then climbs from the better of its motion-model sample
  //     and its own previous pose moved by the correction found ---
  /// Metres: likelihood-field kernel of the fine level (0 = no search); the coarse level uses
  /// twice this on cells of twice the resolution, with a lattice step of one such cell.
  double search_sigma = 0.1;
  double search_window_sigmas = 3;   ///< half-width of the window in the step's motion sigmas
  double search_min_linear = 0.1;    ///< metres: the window is at least this wide (half-width)
  double search_max_linear = 1.0;    ///< metres: and at most this
  double search_min_angular = 0.1;   ///< radians
  double search_max_angular = 1.0;   ///< radians
  double search_range = 10.0;        ///< metres: the returns searched (all if fewer than 10 are)
  double search_prior_weight = 1.0;  ///< weight of log p(x | x_(k-1), u) in the search
  /// Lost-filter recovery: when the search's best pose explains less than this fraction of what
  /// the scans of the previous updates explained (its score per return against their moving
  /// average), the filter is taken to have lost its pose, and the search runs again over every
  /// heading and +-search_recover_linear. 0 = never.
  double search_recover_ratio = 0.5;
  /// The recovery's pose replaces the first search's only when it explains at least this fraction
  /// of the average: as much as a normal update does (a wrong jump breaks the map for good, so it
  /// must be as certain as a good match, not only better than a bad one).
  double search_recover_accept = 0.8;
  double search_recover_linear = 1.5;  ///< metres: x, y half-width of the recovery search
  // --- likelihood p(z | m, x), eq. (13)-(15), (17) ---
  int likelihood_beams = 180;       ///< returns used for the likelihood, evenly spread (0 = all)
  double likelihood_sigma = 0.075;  ///< metres: per-return Gaussian of the obstacle distance
  double likelihood_temperature = 10.0;  ///< the weight update uses eta^(1 / this) (>= 1): the
                                         ///< returns of a scan are not independent
  // --- proposal, eq. (12)-(16) ---
  int proposal_samples = 7;                  ///< K poses around the matched pose: odd, in [1, 27]
  double proposal_step_linear = 0.02;        ///< metres: offset of the K poses in x and y
  double proposal_step_angular = 0.01;       ///< radians: offset of the K poses in theta
  double proposal_min_sigma_linear = 0.005;  ///< metres: added to the fitted Gaussian's x, y sigma
  double proposal_min_sigma_angular =
      0.002;  ///< radians: added to the fitted Gaussian's theta sigma
  // --- loop observations, eq. (L1)-(L4) of docs/LOOP_CLOSURE.md (RbpfSlam::AddLoopObservation) ---
  /// Use verified loops (weights, and path corrections when no particle explains them). Keeps
  /// every processed scan for the map rebuild a correction needs (a few hundred bytes each). Off
  /// by default: loops come from a color camera (the depth-camera profile turns it on).
  bool loop_closure = false;
  /// Eq. (L3): a loop is used when some particle explains it within this squared Mahalanobis
  /// distance (the chi-square 99.9 % quantile for 3 degrees of freedom), and no particle's weight
  /// falls by more than exp(-this / 2) for it (a false loop must not erase every hypothesis).
  double loop_gate_chi2 = 16.27;
  /// Eq. (L6)-(L8): when the best particle, after the weights, is still this far from a loop
  /// (squared Mahalanobis distance; chi-square 95 % for 3 degrees of freedom), its path is
  /// corrected, once a second loop confirms (a particle set that shares one path cannot be
  /// re-weighted into the right place).
  double loop_correct_chi2 = 7.81;
};

/// Empty when `options` is usable; otherwise a message naming the first impossible value
/// ("particles must be >= 1, got 0"). RbpfSlam's constructor throws std::invalid_argument with it.
std::string RbpfOptionsError(const RbpfOptions& options);

}  // namespace testbed::slam
