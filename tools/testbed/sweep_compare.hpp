// A sweep's swept values compared run by run: each value of a swept key against the key's first
// value, on the same scenario, seed and values of the other swept keys, so that a tuning sweep
// reads as "this value against the one before, on the same runs", with the spread of the
// per-run ratios beside the mean. Written to DIR/comparison.csv and into index.html.
//
// Why paired ratios: on the simulated scenarios the ATE of one configuration varies by 2-3 times
// from one seed to the next, much more than a change of an option moves it, so only the ratio of
// two runs on the same seed measures the change; its geometric mean over the pairs, with two
// standard errors of the mean log ratio, says how sure that measurement is. Even then a 40-run
// comparison can move by about 0.1 from one set of seeds to the next
// (docs/ROBUSTNESS_TRIED_HEADING.md): decide on seeds that chose nothing, and on more than one set.
#pragma once

#include <string>
#include <vector>

#include "tools/testbed/sweep_spec.hpp"
#include "tools/testbed/sweep_summary.hpp"

namespace testbed::cli {

/// One swept value against its key's first value, over one scenario or over all of them.
struct PairedComparison {
  std::string key;       ///< the swept key
  std::string baseline;  ///< its first value in the spec
  std::string value;     ///< the value compared (never the baseline)
  std::string scenario;  ///< as written in the spec; "all" for every scenario's pairs together
  bool overall = false;  ///< the "all" row (a scenario may itself be written "all")
  /// Pairs of runs (the value's run and the baseline's on the same scenario, seed and other swept
  /// values) that both finished (passed or an expectation failed) with a finite ate_rmse_m > 0.
  int pairs = 0;
  int unpaired = 0;                  ///< the value's runs without such a pair (errors, missing)
  double ate_baseline_mean_m = 0.0;  ///< mean ate_rmse_m of the baseline's paired runs, m
  double ate_mean_m = 0.0;           ///< mean ate_rmse_m of the value's paired runs, m
  int lower = 0;                     ///< pairs whose value's ATE is below the baseline's
  /// exp(mean of ln(ATE value / ATE baseline)) over the pairs; below 1: the value is better.
  double ratio_geomean = 0.0;
  /// exp(mean -+ 2 standard errors of that mean), the standard error from the pairs' sample
  /// standard deviation; only with 2 or more pairs.
  bool ratio_range_valid = false;
  double ratio_low = 0.0, ratio_high = 0.0;
  int passed_baseline = 0;  ///< of the pairs, baseline runs whose expectations all passed
  int passed = 0;           ///< of the pairs, the value's runs whose expectations all passed
  /// Pairs where both runs report map_precision_2 (a scene with a ground-truth grid), and its
  /// means over them.
  int precision_pairs = 0;
  double precision_baseline_mean = 0.0, precision_mean = 0.0;
};

/// For every swept key (grid order) and each of its values after the first (spec order), the
/// comparison over each scenario (spec order) and then "all". Empty when nothing is swept.
/// `outcomes` are CollectRuns's, one per grid run in its order.
std::vector<PairedComparison> CompareSweptValues(const SweepGrid& grid,
                                                 const std::vector<RunOutcome>& outcomes);

/// comparison.csv (RFC 4180; the range's columns empty without a range).
std::string ComparisonCsv(const std::vector<PairedComparison>& comparisons);

/// For a terminal: per value a heading line, then its "all" line and its scenarios' lines, each
/// indented.
std::string ComparisonText(const std::vector<PairedComparison>& comparisons);

}  // namespace testbed::cli
