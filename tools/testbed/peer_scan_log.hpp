// `testbed map|run --scans-log`: the scans the filter processed, with their odometry, written as a
// CARMEN log (scans.clf) so that a peer filter (GMapping through tools/peers, tools/bench-sim) maps
// exactly the input ours mapped and both are scored against the same ground truth.
#pragma once

#include <string>

#include "hal/carmen_log.hpp"
#include "hal/mapping_loop.hpp"
#include "hal/output_set.hpp"

namespace testbed::cli {

class PeerScanLog {
 public:
  /// Keeps `reading`'s scan and odometry. CARMEN has no code for a beam without information
  /// (NaN: no valid pixel; -inf: nearer than range_min): it is written as a no-return (range_max,
  /// as +inf is). GMapping, through tools/peers, then skips it entirely (without generateMap its
  /// map update, like its score, skips readings beyond maxUrange), as ours skips a NaN.
  void Add(const hal::ScanReading& reading);
  /// Stages scans.clf in `outputs`; false with `*error` (a scan the writer cannot encode).
  bool Stage(hal::OutputSet* outputs, std::string* error) const;
  /// What Stage writes, as CARMEN text; false with `*error` (a scan the writer cannot encode).
  bool Format(std::string* text, std::string* error) const;

 private:
  hal::CarmenLog log_;
};

}  // namespace testbed::cli
