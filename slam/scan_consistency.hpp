// How consistent trajectories are with their own scans, without ground truth. For pairs of scans
// (i, i + gap), scan i + gap is matched against a grid made of scan i alone (eq. (11) with no
// motion prior, eq. (21)-(26) for the grid), and each trajectory's relative pose between the two
// scans is compared with the match. A trajectory whose relative poses the scans contradict, be it
// an estimate or a "ground truth" that is itself a SLAM result, disagrees more. The figure includes
// the matcher's own error (measured in scan_consistency_test.cpp on exact synthetic scans), so it
// ranks trajectories against the same scans rather than giving an absolute accuracy.
#pragma once

#include <vector>

#include "slam/pose2.hpp"
#include "slam/prepared_scan.hpp"
#include "slam/sensor_data.hpp"

namespace testbed::slam {

struct ScanConsistencyOptions {
  int gap = 1;               ///< pairs (i, i + gap), >= 1
  int stride = 1;            ///< a pair every stride-th scan, >= 1
  double resolution = 0.05;  ///< metres per cell of the one-scan grid
  double sigma = 0.05;       ///< metres: the matcher's per-return score width
  /// Which beams make the grid and the match (every return by default).
  PrepareOptions prepare{80.0, 30.0, 0.0, 0, 0};
  /// The match starts from the first trajectory's relative pose. A pair counts only when that
  /// match is well determined: started again from there offset by these in x, y and theta, each
  /// match ends within agree_* of the first. A corridor, which fixes no position along itself, is
  /// left out so.
  double probe_linear = 0.02;    ///< metres
  double probe_angular = 0.01;   ///< radians
  double agree_linear = 0.01;    ///< metres
  double agree_angular = 0.003;  ///< radians
};

struct ScanConsistency {
  int pairs_tried = 0;
  int pairs_used = 0;  ///< pairs with a well-determined match (see ScanConsistencyOptions)
  /// Per trajectory, over the pairs used: RMS of |relative translation - matched translation|
  /// (metres) and of the relative heading's difference from the match's (degrees).
  std::vector<double> rms_trans_m;
  std::vector<double> rms_rot_deg;
};

/// `trajectories[t][i]` is trajectory t's base pose at scans[i] (each the size of `scans`).
/// Throws std::invalid_argument on a size mismatch or an option out of range.
ScanConsistency MeasureScanConsistency(const std::vector<LaserScan>& scans,
                                       const std::vector<std::vector<Pose2>>& trajectories,
                                       const ScanConsistencyOptions& options = {});

}  // namespace testbed::slam
