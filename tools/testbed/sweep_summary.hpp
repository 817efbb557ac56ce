// Collecting a sweep: each run's DIR/runs/NAME/{exit_code,metrics.json} read into an outcome, and
// the sweep's DIR/summary.csv (deterministic figures only: byte-identical however the runs were
// run), DIR/timing.csv (wall-clock figures) and DIR/index.html (sweep_html.hpp).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "tools/testbed/sweep_spec.hpp"

namespace testbed::cli {

struct PairedComparison;  // sweep_compare.hpp

enum class RunStatus { kPassed, kExpectationFailed, kError, kMissing };

/// "passed", "expectation failed", "error", "missing".
const char* StatusText(RunStatus status);

/// One entry of metrics.json's "expectations" object (texts as written in the file).
struct Expectation {
  std::string name, value, limit;
  bool pass = false;
};

/// What a run left in its folder.
struct RunOutcome {
  RunStatus status = RunStatus::kMissing;
  std::string exit_code;                       ///< DIR/runs/NAME/exit_code, "" when absent
  std::map<std::string, std::string> metrics;  ///< metrics.json's top-level scalars, as written
  std::vector<Expectation> expectations;       ///< file order
  std::string note;                            ///< why it is an error, when it is not the code
  bool has_report = false;                     ///< report.png exists
};

struct SweepTally {
  int runs = 0, passed = 0, expectation_failed = 0, errors = 0, missing = 0;
};

/// The metrics.json fields of summary.csv, after name, scenario, seed, the swept keys, status and
/// exit_code (and before failed_expectations).
const std::vector<std::string>& SummaryMetricFields();
/// The wall-clock fields of timing.csv and index.html, never in summary.csv.
const std::vector<std::string>& TimingFields();

/// Reads one run's folder. Status: exit code 0 -> passed, 3 -> expectation failed, any other ->
/// error; 0 or 3 without a readable metrics.json, or with "ended": "interrupted" -> error; no
/// exit_code but a metrics.json (a job line run by hand without its tail) -> from "ended" and
/// "passed"; neither -> missing.
RunOutcome CollectRun(const std::string& run_folder);

/// CollectRun for every run of the grid, in its order.
std::vector<RunOutcome> CollectRuns(const std::string& dir, const SweepGrid& grid);

SweepTally Tally(const std::vector<RunOutcome>& outcomes);
/// "N runs: P passed, E expectation failed, X errors, M missing".
std::string TallyText(const SweepTally& tally);
/// The sweep's exit code: 1 if a run errored or is missing, else 3 if an expectation failed, else
/// 0.
int SweepExitCode(const SweepTally& tally);

/// The names of the failed expectations, space-separated, file order.
std::string FailedExpectations(const RunOutcome& outcome);

/// metrics.json's top-level scalar `key` as written; "" when absent.
std::string Metric(const RunOutcome& o, const std::string& key);
/// `text` as a finite number (the whole of it); false for "", other text, overflow, inf or NaN.
bool FiniteNumber(const std::string& text, double* value);
/// The run's value of `set:` key `key` as written; "" when it has none.
std::string SetValue(const SweepRun& run, const std::string& key);

/// One RFC 4180 field: quoted (inner quotes doubled) when it holds a comma, a quote or a newline.
std::string CsvField(const std::string& text);
/// The fields as one CSV line, "\n"-terminated.
std::string CsvRow(const std::vector<std::string>& fields);

/// summary.csv (RFC 4180; missing values empty).
std::string SummaryCsv(const SweepGrid& grid, const std::vector<RunOutcome>& outcomes);
/// timing.csv: name, status, then TimingFields().
std::string TimingCsv(const SweepGrid& grid, const std::vector<RunOutcome>& outcomes);

/// Writes DIR/summary.csv, DIR/timing.csv, DIR/index.html and, when `comparisons`
/// (CompareSweptValues of the same grid and outcomes, sweep_compare.hpp) is not empty,
/// DIR/comparison.csv, atomically; an empty one removes a comparison.csv left by an earlier sweep
/// into DIR. False with *error.
bool WriteSweepSummary(const std::string& dir, const SweepGrid& grid,
                       const std::vector<RunOutcome>& outcomes,
                       const std::vector<PairedComparison>& comparisons, std::string* error);

}  // namespace testbed::cli
