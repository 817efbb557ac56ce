// Loop closure from the camera's color images in a mapping run (issue 15, docs/LOOP_CLOSURE.md):
// every keyframe the scan source hands out (hal::DeviceScanSource::RequestKeyframes) goes into
// loop::PlaceRecognizer; a verified match becomes a slam::LoopObservation for the filter, which
// accepts or rejects it against its particles. Where the run knows the truth (simulation), each
// loop is scored: was it a true loop, and were true loops found (precision and recall).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hal/mapping_loop.hpp"
#include "loop/place_recognizer.hpp"
#include "slam/loop_observation.hpp"

namespace testbed::cli {

struct LoopClosureOptions {
  double keyframe_distance_m = 0.5;  ///< m of odometry between keyframes
  double keyframe_angle_rad = 0.35;  ///< rad turned between keyframes (20 degrees)
  loop::PlaceRecognitionOptions places;
  /// Ground-truth scoring: a verified loop is correct when its relative pose is within these of
  /// the true one (m, rad).
  double correct_within_m = 0.3;
  double correct_within_rad = 0.1;
  /// A keyframe could have closed a loop when an older one (min_travel_m of path behind) lay
  /// within these of it in truth (m, rad: the camera's views overlap): recall's denominator.
  double opportunity_within_m = 1.0;
  double opportunity_within_rad = 0.5;
};

/// One verified loop and what became of it.
struct LoopEvent {
  std::int64_t keyframe_stamp_ns = 0;  ///< the older keyframe
  std::int64_t query_stamp_ns = 0;     ///< the new one
  int query_keyframe = -1;             ///< the new one's index
  int matches = 0, inliers = 0;
  slam::Pose2 relative;                   ///< the observed relative pose
  slam::LoopOutcome outcome;              ///< the filter's verdict
  bool scored = false;                    ///< ground truth known at both keyframes
  bool correct = false;                   ///< within correct_within_* of the true relative pose
  double error_m = 0.0, error_rad = 0.0;  ///< against the true relative pose (scored only)
};

class LoopClosure {
 public:
  explicit LoopClosure(const hal::CameraMount& mount, const LoopClosureOptions& options = {});

  /// MappingOptions::on_keyframe: the reading's keyframe into place recognition, a verified match
  /// into the filter.
  void OnKeyframe(const hal::ScanReading& reading, slam::RbpfSlam* slam);

  const std::vector<LoopEvent>& events() const { return events_; }
  /// `,\n  "loop_closure": {...}` for metrics.json (counts, cost, and with the truth precision and
  /// recall).
  std::string MetricsJson() const;
  /// loops.csv: one row per verified loop (stamps, matches, inliers, relative pose, the filter's
  /// verdict and distances, and with the truth whether it was true and its error).
  std::string Csv() const;
  /// One line for the run summary.
  std::string Summary() const;
  /// Whether the truth scored the loops, and the used loops that were true and false.
  bool Scored(long* true_loops, long* false_loops) const;

 private:
  struct Counts {
    long accepted = 0, corrected = 0, pending = 0, implausible = 0;  // of the verified
    long scored = 0, verified_correct = 0, accepted_scored = 0, accepted_correct = 0;
    long opportunities = 0;  // keyframes that had a true loop to find
    long recalled = 0;       // of those, the ones that got an accepted true loop
  };
  void Score(LoopEvent* event, int old_keyframe, int new_keyframe) const;
  bool HadOpportunity(int new_keyframe) const;
  Counts Tally() const;

  const LoopClosureOptions options_;
  const hal::CameraMount mount_;
  std::unique_ptr<loop::PlaceRecognizer> places_;  // built at the first keyframe (its intrinsics)
  // Per keyframe with color (indexed as places_->keyframes()): the true pose, when known.
  std::vector<std::optional<slam::Pose2>> truth_;
  std::vector<char> opportunity_;  // per keyframe with color: a loop was there
  std::vector<LoopEvent> events_;
  double travelled_m_ = 0.0;
  std::optional<slam::Pose2> last_odometry_;
  long keyframes_ = 0, without_color_ = 0, compared_ = 0, candidates_ = 0;
  long features_ = 0;
  double seconds_ = 0.0;  // wall time in place recognition
};

}  // namespace testbed::cli
