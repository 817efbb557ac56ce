#include "tools/testbed/sweep_summary.hpp"

#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "config/yaml_fields.hpp"
#include "hal/atomic_file.hpp"
#include "tools/testbed/sweep_compare.hpp"
#include "tools/testbed/sweep_html.hpp"
#include "tools/testbed/sweep_jobs.hpp"

namespace testbed::cli {
namespace {

std::string Trimmed(const std::string& text) {
  const auto begin = text.find_first_not_of(" \t\r\n");
  if (begin == std::string::npos) return "";
  return text.substr(begin, text.find_last_not_of(" \t\r\n") - begin + 1);
}

bool ReadText(const std::string& path, std::string* out) {
  std::ifstream in(path);
  if (!in) return false;
  std::stringstream text;
  text << in.rdbuf();
  *out = text.str();
  return true;
}

// metrics.json's scalars and expectations. False with *note when it is absent or unreadable.
bool ReadMetrics(const std::string& path, RunOutcome* outcome) {
  if (!std::filesystem::exists(path)) {
    outcome->note = "no metrics.json";
    return false;
  }
  YAML::Node root;
  std::string error;
  if (!config::LoadYamlFile(path, "metrics file", &root, &error, std::uintmax_t{64} << 20) ||
      !root.IsMap()) {
    outcome->note = error.empty() ? "metrics.json is not a JSON object" : error;
    return false;
  }
  for (const auto& item : root) {
    if (item.second.IsScalar()) outcome->metrics[item.first.Scalar()] = item.second.Scalar();
  }
  const YAML::Node& constant_root = root;
  const YAML::Node expectations = constant_root["expectations"];
  if (expectations && expectations.IsMap()) {
    for (const auto& item : expectations) {
      Expectation e{item.first.Scalar(), "", "", false};
      const YAML::Node& x = item.second;
      if (x.IsMap()) {
        if (x["value"] && x["value"].IsScalar()) e.value = x["value"].Scalar();
        if (x["limit"] && x["limit"].IsScalar()) e.limit = x["limit"].Scalar();
        e.pass = x["pass"] && x["pass"].IsScalar() && x["pass"].Scalar() == "true";
      }
      outcome->expectations.push_back(e);
    }
  }
  return true;
}

}  // namespace

std::string Metric(const RunOutcome& o, const std::string& key) {
  const auto it = o.metrics.find(key);
  return it == o.metrics.end() ? std::string() : it->second;
}

bool FiniteNumber(const std::string& text, double* value) {
  if (text.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (*end != '\0' || errno != 0 || !std::isfinite(v)) return false;
  *value = v;
  return true;
}

std::string SetValue(const SweepRun& run, const std::string& key) {
  for (const auto& [k, v] : run.set)
    if (k == key) return v;
  return "";
}

std::string CsvField(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string CsvRow(const std::vector<std::string>& fields) {
  std::string row;
  for (std::size_t i = 0; i < fields.size(); ++i) row += (i ? "," : "") + CsvField(fields[i]);
  return row + "\n";
}

const char* StatusText(RunStatus status) {
  switch (status) {
    case RunStatus::kPassed:
      return "passed";
    case RunStatus::kExpectationFailed:
      return "expectation failed";
    case RunStatus::kError:
      return "error";
    case RunStatus::kMissing:
      break;
  }
  return "missing";
}

const std::vector<std::string>& SummaryMetricFields() {
  static const std::vector<std::string> kFields = {
      "ate_rmse_m",         "odometry_ate_rmse_m",      "final_error_m", "sensor_seconds",
      "map_precision_1",    "map_precision_2",          "map_recall_1",  "map_recall_2",
      "map_free_agreement", "map_occupied_beyond_0.5m", "ended",         "passed"};
  return kFields;
}

const std::vector<std::string>& TimingFields() {
  static const std::vector<std::string> kFields = {
      "wall_seconds", "real_time_factor", "update_ms_mean", "update_ms_p95", "peak_rss_mb"};
  return kFields;
}

RunOutcome CollectRun(const std::string& run_folder) {
  RunOutcome o;
  std::string code_text;
  const bool has_code = ReadText(run_folder + "/exit_code", &code_text);
  o.exit_code = Trimmed(code_text);
  const bool has_metrics = ReadMetrics(run_folder + "/metrics.json", &o);
  o.has_report = std::filesystem::exists(run_folder + "/report.png");
  if (!has_code) {
    if (!has_metrics && o.note == "no metrics.json") {
      o.status = RunStatus::kMissing;
      o.note = "not run (or not finished)";
    } else if (!has_metrics || Metric(o, "ended") == "error" ||
               Metric(o, "ended") == "interrupted") {
      o.status = RunStatus::kError;
    } else {
      o.status =
          Metric(o, "passed") == "false" ? RunStatus::kExpectationFailed : RunStatus::kPassed;
      o.note = "no exit_code: status from metrics.json";
    }
    return o;
  }
  if (o.exit_code == "0" || o.exit_code == "3") {
    o.status = !has_metrics         ? RunStatus::kError
               : o.exit_code == "0" ? RunStatus::kPassed
                                    : RunStatus::kExpectationFailed;
    if (has_metrics && Metric(o, "ended") == "interrupted") {  // its figures cover part of it
      o.status = RunStatus::kError;
      o.note = "interrupted";
    }
  } else {
    o.status = RunStatus::kError;
    o.note = o.exit_code.empty() ? "empty exit_code" : "exit code " + o.exit_code;
    if (o.exit_code == "2") o.note += " (usage or config error: see log.txt)";
  }
  return o;
}

std::vector<RunOutcome> CollectRuns(const std::string& dir, const SweepGrid& grid) {
  std::vector<RunOutcome> outcomes;
  for (const SweepRun& run : grid.runs) outcomes.push_back(CollectRun(RunFolder(dir, run)));
  return outcomes;
}

SweepTally Tally(const std::vector<RunOutcome>& outcomes) {
  SweepTally t;
  for (const RunOutcome& o : outcomes) {
    ++t.runs;
    switch (o.status) {
      case RunStatus::kPassed:
        ++t.passed;
        break;
      case RunStatus::kExpectationFailed:
        ++t.expectation_failed;
        break;
      case RunStatus::kError:
        ++t.errors;
        break;
      case RunStatus::kMissing:
        ++t.missing;
        break;
    }
  }
  return t;
}

std::string TallyText(const SweepTally& t) {
  return std::to_string(t.runs) + " runs: " + std::to_string(t.passed) + " passed, " +
         std::to_string(t.expectation_failed) + " expectation failed, " + std::to_string(t.errors) +
         " errors, " + std::to_string(t.missing) + " missing";
}

int SweepExitCode(const SweepTally& t) {
  if (t.errors > 0 || t.missing > 0) return 1;
  return t.expectation_failed > 0 ? 3 : 0;
}

std::string FailedExpectations(const RunOutcome& o) {
  std::string names;
  for (const Expectation& e : o.expectations)
    if (!e.pass) names += (names.empty() ? "" : " ") + e.name;
  return names;
}

std::string SummaryCsv(const SweepGrid& grid, const std::vector<RunOutcome>& outcomes) {
  std::vector<std::string> header = {"name", "scenario", "seed"};
  header.insert(header.end(), grid.swept_keys.begin(), grid.swept_keys.end());
  header.insert(header.end(), {"status", "exit_code"});
  header.insert(header.end(), SummaryMetricFields().begin(), SummaryMetricFields().end());
  header.push_back("failed_expectations");
  std::string csv = CsvRow(header);
  for (std::size_t i = 0; i < grid.runs.size() && i < outcomes.size(); ++i) {
    const SweepRun& run = grid.runs[i];
    const RunOutcome& o = outcomes[i];
    std::vector<std::string> row = {run.name, run.scenario, std::to_string(run.seed)};
    for (const std::string& key : grid.swept_keys) row.push_back(SetValue(run, key));
    row.insert(row.end(), {StatusText(o.status), o.exit_code});
    for (const std::string& f : SummaryMetricFields()) row.push_back(Metric(o, f));
    row.push_back(FailedExpectations(o));
    csv += CsvRow(row);
  }
  return csv;
}

std::string TimingCsv(const SweepGrid& grid, const std::vector<RunOutcome>& outcomes) {
  std::vector<std::string> header = {"name", "status"};
  header.insert(header.end(), TimingFields().begin(), TimingFields().end());
  std::string csv = CsvRow(header);
  for (std::size_t i = 0; i < grid.runs.size() && i < outcomes.size(); ++i) {
    std::vector<std::string> row = {grid.runs[i].name, StatusText(outcomes[i].status)};
    for (const std::string& f : TimingFields()) row.push_back(Metric(outcomes[i], f));
    csv += CsvRow(row);
  }
  return csv;
}

bool WriteSweepSummary(const std::string& dir, const SweepGrid& grid,
                       const std::vector<RunOutcome>& outcomes,
                       const std::vector<PairedComparison>& comparisons, std::string* error) {
  if (!hal::WriteFileAtomically(dir + "/summary.csv", SummaryCsv(grid, outcomes), error) ||
      !hal::WriteFileAtomically(dir + "/timing.csv", TimingCsv(grid, outcomes), error) ||
      !hal::WriteFileAtomically(dir + "/index.html", SweepIndexHtml(grid, outcomes, comparisons),
                                error))
    return false;
  if (comparisons.empty()) {
    // A folder re-used by a spec that no longer sweeps values keeps no stale comparison.
    std::error_code ignored;
    std::filesystem::remove(dir + "/comparison.csv", ignored);
    return true;
  }
  return hal::WriteFileAtomically(dir + "/comparison.csv", ComparisonCsv(comparisons), error);
}

}  // namespace testbed::cli
