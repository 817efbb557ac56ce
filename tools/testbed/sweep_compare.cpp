#include "tools/testbed/sweep_compare.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <utility>

namespace testbed::cli {
namespace {

// The metric as a finite number, or false when absent or not one.
bool Number(const RunOutcome& o, const char* key, double* value) {
  return FiniteNumber(Metric(o, key), value);
}

// A run that finished with an ATE a ratio can be taken of.
bool UsableAte(const RunOutcome& o, double* ate) {
  const bool finished = o.status == RunStatus::kPassed || o.status == RunStatus::kExpectationFailed;
  return finished && Number(o, "ate_rmse_m", ate) && *ate > 0.0;
}

// What pairs a run with its baseline for `key`: scenario, seed and every other swept value.
std::string PairingKey(const SweepGrid& grid, const SweepRun& run, const std::string& key) {
  std::string id = run.scenario_path + '\n' + std::to_string(run.seed);
  for (const std::string& k : grid.swept_keys)
    if (k != key) id += '\n' + k + '=' + SetValue(run, k);
  return id;
}

// Sums over the pairs of one (key, value, scenario) cell.
struct Accumulator {
  int pairs = 0, unpaired = 0, lower = 0, passed_baseline = 0, passed = 0, precision_pairs = 0;
  double ate_baseline = 0.0, ate = 0.0, log_ratio = 0.0, log_ratio_sq = 0.0;
  double precision_baseline = 0.0, precision = 0.0;

  void Add(const RunOutcome& base, double ate_base, const RunOutcome& run, double ate_run) {
    ++pairs;
    ate_baseline += ate_base;
    ate += ate_run;
    const double r = std::log(ate_run / ate_base);
    log_ratio += r;
    log_ratio_sq += r * r;
    if (ate_run < ate_base) ++lower;
    if (base.status == RunStatus::kPassed) ++passed_baseline;
    if (run.status == RunStatus::kPassed) ++passed;
    double pb = 0.0, pr = 0.0;
    if (Number(base, "map_precision_2", &pb) && Number(run, "map_precision_2", &pr)) {
      ++precision_pairs;
      precision_baseline += pb;
      precision += pr;
    }
  }

  PairedComparison Result(const std::string& key, const std::string& baseline,
                          const std::string& value, const std::string& scenario) const {
    PairedComparison c;
    c.key = key;
    c.baseline = baseline;
    c.value = value;
    c.scenario = scenario;
    c.pairs = pairs;
    c.unpaired = unpaired;
    c.lower = lower;
    c.passed_baseline = passed_baseline;
    c.passed = passed;
    c.precision_pairs = precision_pairs;
    if (pairs > 0) {
      const double n = pairs;
      c.ate_baseline_mean_m = ate_baseline / n;
      c.ate_mean_m = ate / n;
      const double mean = log_ratio / n;
      c.ratio_geomean = std::exp(mean);
      if (pairs >= 2) {
        // Sample variance of the log ratios; rounding can leave a tiny negative.
        const double variance = std::max(0.0, (log_ratio_sq - n * mean * mean) / (n - 1.0));
        const double se = std::sqrt(variance / n);
        c.ratio_range_valid = true;
        c.ratio_low = std::exp(mean - 2.0 * se);
        c.ratio_high = std::exp(mean + 2.0 * se);
      }
    }
    if (precision_pairs > 0) {
      c.precision_baseline_mean = precision_baseline / precision_pairs;
      c.precision_mean = precision / precision_pairs;
    }
    return c;
  }
};

std::string Fixed(double v, int digits) {
  char out[32];
  std::snprintf(out, sizeof out, "%.*f", digits, v);
  return out;
}

}  // namespace

std::vector<PairedComparison> CompareSweptValues(const SweepGrid& grid,
                                                 const std::vector<RunOutcome>& outcomes) {
  std::vector<PairedComparison> out;
  if (outcomes.size() != grid.runs.size()) return out;
  std::vector<std::string> scenarios;  // spec order (first appearance in the grid)
  for (const SweepRun& run : grid.runs) {
    bool seen = false;
    for (const std::string& s : scenarios) seen = seen || s == run.scenario;
    if (!seen) scenarios.push_back(run.scenario);
  }
  for (const std::string& key : grid.swept_keys) {
    // Values in spec order: the grid is the spec's product, so first appearance is file order.
    std::vector<std::string> values;
    for (const SweepRun& run : grid.runs) {
      const std::string v = SetValue(run, key);
      bool seen = false;
      for (const std::string& s : values) seen = seen || s == v;
      if (!seen) values.push_back(v);
    }
    if (values.size() < 2) continue;
    std::map<std::string, std::size_t> baseline_run;  // pairing key -> run index
    for (std::size_t i = 0; i < grid.runs.size(); ++i)
      if (SetValue(grid.runs[i], key) == values[0])
        baseline_run[PairingKey(grid, grid.runs[i], key)] = i;
    for (std::size_t v = 1; v < values.size(); ++v) {
      std::map<std::string, Accumulator> by_scenario;
      Accumulator all;
      for (std::size_t i = 0; i < grid.runs.size(); ++i) {
        const SweepRun& run = grid.runs[i];
        if (SetValue(run, key) != values[v]) continue;
        Accumulator& cell = by_scenario[run.scenario];
        const auto base = baseline_run.find(PairingKey(grid, run, key));
        double ate_base = 0.0, ate_run = 0.0;
        if (base == baseline_run.end() || !UsableAte(outcomes[base->second], &ate_base) ||
            !UsableAte(outcomes[i], &ate_run)) {
          ++cell.unpaired;
          ++all.unpaired;
          continue;
        }
        cell.Add(outcomes[base->second], ate_base, outcomes[i], ate_run);
        all.Add(outcomes[base->second], ate_base, outcomes[i], ate_run);
      }
      for (const std::string& s : scenarios) {
        const auto it = by_scenario.find(s);
        if (it != by_scenario.end()) out.push_back(it->second.Result(key, values[0], values[v], s));
      }
      out.push_back(all.Result(key, values[0], values[v], "all"));
      out.back().overall = true;
    }
  }
  return out;
}

std::string ComparisonCsv(const std::vector<PairedComparison>& comparisons) {
  std::string csv = CsvRow(
      {"key", "baseline", "value", "scenario", "pairs", "unpaired", "ate_baseline_mean_m",
       "ate_mean_m", "lower", "ratio_geomean", "ratio_low_2se", "ratio_high_2se", "passed_baseline",
       "passed", "precision_pairs", "map_precision_2_baseline_mean", "map_precision_2_mean"});
  for (const PairedComparison& c : comparisons) {
    const bool any = c.pairs > 0;
    const bool precision = c.precision_pairs > 0;
    csv += CsvRow(
        {c.key, c.baseline, c.value, c.scenario, std::to_string(c.pairs),
         std::to_string(c.unpaired), any ? Fixed(c.ate_baseline_mean_m, 6) : "",
         any ? Fixed(c.ate_mean_m, 6) : "", std::to_string(c.lower),
         any ? Fixed(c.ratio_geomean, 4) : "", c.ratio_range_valid ? Fixed(c.ratio_low, 4) : "",
         c.ratio_range_valid ? Fixed(c.ratio_high, 4) : "", std::to_string(c.passed_baseline),
         std::to_string(c.passed), std::to_string(c.precision_pairs),
         precision ? Fixed(c.precision_baseline_mean, 4) : "",
         precision ? Fixed(c.precision_mean, 4) : ""});
  }
  return csv;
}

std::string ComparisonText(const std::vector<PairedComparison>& comparisons) {
  std::string text;
  // "all" is last of each value's group in the vector; print it first, the scenarios after.
  std::size_t group_start = 0;
  for (std::size_t i = 0; i < comparisons.size(); ++i) {
    if (!comparisons[i].overall) continue;
    std::vector<const PairedComparison*> group = {&comparisons[i]};
    for (std::size_t j = group_start; j < i; ++j) group.push_back(&comparisons[j]);
    group_start = i + 1;
    const PairedComparison& a = *group[0];
    text += a.key + "=" + a.value + " against " + a.baseline +
            " (paired by scenario, seed and the other swept values; ATE mean m, lower on, "
            "geometric mean of the per-run ratios with 2 SE):\n";
    for (const PairedComparison* c : group) {
      text += "  " + c->scenario + ": ";
      if (c->pairs == 0) {
        text += "no pairs";
      } else {
        text += Fixed(c->ate_baseline_mean_m, 3) + " -> " + Fixed(c->ate_mean_m, 3) + ", " +
                std::to_string(c->lower) + " / " + std::to_string(c->pairs) + ", " +
                Fixed(c->ratio_geomean, 3);
        if (c->ratio_range_valid)
          text += " (" + Fixed(c->ratio_low, 3) + "-" + Fixed(c->ratio_high, 3) + ")";
        text +=
            ", passed " + std::to_string(c->passed_baseline) + " -> " + std::to_string(c->passed);
      }
      if (c->unpaired > 0) text += ", " + std::to_string(c->unpaired) + " unpaired";
      text += "\n";
    }
  }
  return text;
}

}  // namespace testbed::cli
