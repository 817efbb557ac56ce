// Options of the RBPF SLAM filter: one struct of the filter's own fields and one sub-struct per
// component, each defined beside the component that consumes it (documented there with units and
// defaults). The defaults are the `lidar` profile (slam/rbpf_profiles.hpp). Parsing from text
// (`--set key=value`, YAML) lives outside slam/; slam/rbpf_options_fields.hpp names every field
// with its flat key (`match_sigma` is match.score_sigma).
#pragma once

#include <string>

#include "slam/correlative_search.hpp"
#include "slam/loop_observation.hpp"
#include "slam/map_update.hpp"
#include "slam/motion_model.hpp"
#include "slam/odometry_calibration.hpp"
#include "slam/prepared_scan.hpp"
#include "slam/proposal.hpp"
#include "slam/scan_matcher.hpp"
#include "slam/update_gate.hpp"

namespace testbed::slam {

struct RbpfOptions {
  // --- the filter ---
  int particles = 30;               ///< N, in [1, 10000]
  double resample_threshold = 0.5;  ///< resample when N_eff < threshold * N (eq. (19)), in [0, 1]
  /// Metres: odometry poses must lie within +-max_map_extent / 2 of the first in x and y (the map's
  /// memory grows with its bounding box: a corrupt odometry jump of kilometres would take
  /// gigabytes); AddScan throws std::out_of_range beyond, and on a non-finite pose. A building is
  /// a few hundred metres.
  double max_map_extent = 1000.0;
  // --- its components ---
  UpdateOptions update;  ///< when a scan is processed (slam/update_gate.hpp)
  MotionNoise motion;    ///< odometry motion model, eq. (1)-(4) (slam/motion_model.hpp)
  /// The odometry's scale errors, learnt online (slam/odometry_calibration.hpp).
  OdometryCalibrationOptions calibration;
  PrepareOptions scan;           ///< the beams used and their ranges (slam/prepared_scan.hpp)
  MapOptions map;                ///< the per-particle grid, eq. (21)-(26) (slam/map_update.hpp)
  SearchOptions search;          ///< the wide-basin search (slam/correlative_search.hpp)
  MatcherOptions match;          ///< the scan match, eq. (11) (slam/scan_matcher.hpp)
  LikelihoodOptions likelihood;  ///< p(z | m, x), eq. (13)-(15), (17) (slam/scan_matcher.hpp)
  ProposalOptions proposal;      ///< the improved proposal, eq. (12)-(16) (slam/proposal.hpp)
  LoopOptions loop;              ///< loop observations, eq. (L1)-(L8) (slam/loop_observation.hpp)
};

/// Empty when `options` is usable; otherwise a message naming the first impossible value by its
/// key ("particles must be >= 1, got 0"). RbpfSlam's constructor throws std::invalid_argument with
/// it.
std::string RbpfOptionsError(const RbpfOptions& options);

}  // namespace testbed::slam
