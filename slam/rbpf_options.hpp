// Options of the RBPF SLAM filter: one struct, documented defaults and units. Parsing from text
// (`--set key=value`, YAML) lives outside slam/; see slam/rbpf_options_table.hpp for the key table.
#pragma once

namespace testbed::slam {

struct RbpfOptions {
  // --- filter ---
  int particles = 30;                  ///< N
  double resample_threshold = 0.5;     ///< resample when N_eff < threshold * N (eq. (19))
  // --- update policy ---
  double linear_update = 1.0;          ///< metres travelled before the next update (GMapping default)
  double angular_update = 0.5;         ///< radians turned before the next update (GMapping default)
  bool update_every_scan = false;      ///< ignore the two distances above and process every scan
  // --- odometry motion model, eq. (1)-(4); GMapping names in brackets ---
  double alpha_rot_from_rot = 0.1;     ///< [stt] rad/rad
  double alpha_rot_from_trans = 0.2;   ///< [str] rad/m
  double alpha_trans_from_trans = 0.1; ///< [srr] m/m
  double alpha_trans_from_rot = 0.2;   ///< [srt] m/rad
  // --- map, eq. (21)-(26) ---
  double resolution = 0.05;            ///< metres per cell
  double max_range = 80.0;             ///< metres: beams beyond are ignored
  double max_usable_range = 30.0;      ///< metres: longer beams and no-returns clear free space to here
  double log_odds_occupied = 0.85;     ///< delta_l of the end cell (eq. (24))
  double log_odds_free = -0.4;         ///< delta_l of the cells before it (eq. (24))
  double log_odds_clamp = 5.0;         ///< |l| is clamped to this (keeps the map adaptable)
  // --- scan matching, eq. (11), and proposal, eq. (12)-(16) ---
  double min_score = 0.0;              ///< [minimumScore] below this match score use the motion model
  int proposal_samples = 9;            ///< K samples around the matched pose (eq. (13)-(15))
};

}  // namespace testbed::slam
