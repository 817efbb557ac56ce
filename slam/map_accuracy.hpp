// Scoring an estimated occupancy map against a ground-truth grid (e.g. sim's rasteriser): precision
// and recall of the occupied cells within a tolerance, and how much of the estimated free space is
// free in truth. Cells are compared through their centres, mapped by the trajectory alignment.
//
// Definitions (p = a cell's probability of being occupied):
//   estimate: occupied p >= occupied_threshold; free 0 <= p <= free_threshold; known = occupied or
//             free; every other cell (p < 0 never observed, or between the thresholds) is neither.
//   truth:    occupied p >= 0.5, free 0 <= p < 0.5 (the rasteriser writes 1 and 0 only).
//   Each estimate cell's centre is mapped into the truth frame by `estimate_to_truth` and falls in
//   the truth cell containing it (or outside the truth grid). "Within k cells" of a truth cell c is
//   the (2k + 1) x (2k + 1) block of truth cells centred on c (Chebyshev distance <= k).
//   precision(k): among estimated occupied cells, the fraction whose centre falls within k cells
//                 of a truth-occupied cell; centres outside the truth grid never match.
//   recall(k):    among truth-occupied cells that the estimate observed, i.e. within k cells of a
//                 truth cell containing a known estimate centre, the fraction within k cells of a
//                 truth cell containing an occupied estimate centre. Walls the robot never came
//                 near are not counted; the same k keeps "recalled" a subset of "observed".
//   free agreement: among estimated free cells whose centre falls on a known truth cell, the
//                 fraction on a truth-free cell.
//   A fraction whose denominator is 0 is 0 with its `*_valid` flag false.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "slam/pose2.hpp"
#include "slam/rbpf.hpp"

namespace testbed::slam {

struct MapAccuracyOptions {
  /// Estimate p >= this is occupied, in (free_threshold, 1]; both compared as float, like p.
  double occupied_threshold = 0.65;
  double free_threshold = 0.35;  ///< estimate 0 <= p <= this is free, in [0, occupied)
  /// Tolerances k in truth cells (each >= 0), one ToleranceAccuracy each, in this order.
  std::vector<int> tolerances_cells = {1, 2};
};

/// Precision and recall at one tolerance; counts are cells.
struct ToleranceAccuracy {
  int tolerance_cells = 0;            ///< k
  std::int64_t matched_occupied = 0;  ///< estimated occupied cells within k of truth-occupied
  double precision = 0.0;             ///< matched_occupied / MapAccuracy::estimated_occupied
  bool precision_valid = false;       ///< estimated_occupied > 0
  std::int64_t truth_observed = 0;    ///< truth-occupied cells within k of a known estimate cell
  std::int64_t truth_recalled = 0;    ///< those also within k of an estimated occupied cell
  double recall = 0.0;                ///< truth_recalled / truth_observed
  bool recall_valid = false;          ///< truth_observed > 0
  /// The estimated occupied cells that are not matched (what precision(k) counts against, those
  /// outside the truth grid included), as row-major indices into the estimate grid, ascending.
  std::vector<std::int64_t> unmatched_cells;
};

struct MapAccuracy {
  std::int64_t estimated_occupied = 0;          ///< estimate cells classed occupied
  std::int64_t estimated_occupied_outside = 0;  ///< of those, centres outside the truth grid
  std::int64_t estimated_free = 0;              ///< estimate cells classed free
  std::int64_t estimated_free_compared = 0;     ///< of those, centres on a known truth cell
  std::int64_t free_on_truth_free = 0;          ///< of those, on a truth-free cell
  double free_agreement = 0.0;                  ///< free_on_truth_free / estimated_free_compared
  bool free_agreement_valid = false;            ///< estimated_free_compared > 0
  std::int64_t truth_occupied = 0;              ///< all truth-occupied cells, observed or not
  std::vector<ToleranceAccuracy> within;        ///< one per MapAccuracyOptions::tolerances_cells
};

/// Scores `estimate` (SLAM frame) against `truth` (truth frame); `estimate_to_truth` maps
/// estimate-frame points into the truth frame (TrajectoryErrors::alignment). The grids may differ
/// in resolution, origin and size; either may be empty (0 x 0), which gives zero counts. Runs in
/// O(estimate cells + truth cells * number of tolerances). Returns false with `*error` for a grid
/// whose probability size is not width * height, a non-positive resolution, thresholds out of
/// order, a negative tolerance or a non-finite alignment.
bool EvaluateMapAccuracy(const ProbabilityGrid& estimate, const ProbabilityGrid& truth,
                         const Pose2& estimate_to_truth, const MapAccuracyOptions& options,
                         MapAccuracy* accuracy, std::string* error);

}  // namespace testbed::slam
