#include "tools/testbed/sweep_html.hpp"

#include <cstdio>

#include "tools/testbed/sweep_compare.hpp"

namespace testbed::cli {
namespace {

constexpr char kStyle[] =
    "body{font-family:sans-serif;margin:1.5em;color:#222}\n"
    "h1{font-size:1.4em;margin:0 0 .3em}\n"
    "p{margin:.3em 0}\n"
    ".tally b{margin-right:.8em}\n"
    ".bad{color:#b00}\n"
    "table{border-collapse:collapse;font-size:13px;margin-top:1em}\n"
    "th,td{border:1px solid #ccc;padding:3px 6px;text-align:right;vertical-align:middle}\n"
    "th{background:#eee;position:sticky;top:0}\n"
    "td.t{text-align:left}\n"
    "td.x{text-align:left;min-width:14em}\n"
    "tr.expectation td{background:#fff1cc}\n"
    "tr.error td{background:#fcdcdc}\n"
    "tr.missing td{background:#eee;color:#777}\n"
    "tr.all td{font-weight:bold}\n"
    "h2{font-size:1.1em;margin:1.2em 0 .2em}\n"
    "img{width:160px;display:block}\n";

// A table column: its heading and the metrics.json key it shows (the heading's tooltip).
struct Column {
  const char* heading;
  const char* key;
  bool text = false;  // left-aligned
};

constexpr Column kColumns[] = {
    {"ATE m", "ate_rmse_m"},
    {"odom. ATE m", "odometry_ate_rmse_m"},
    {"final err. m", "final_error_m"},
    {"sensor s", "sensor_seconds"},
    {"prec. 1", "map_precision_1"},
    {"prec. 2", "map_precision_2"},
    {"recall 1", "map_recall_1"},
    {"recall 2", "map_recall_2"},
    {"free agr.", "map_free_agreement"},
    {"cells > 0.5 m", "map_occupied_beyond_0.5m"},
    {"ended", "ended", true},
};
constexpr Column kTimingColumns[] = {{"wall s", "wall_seconds"}, {"RTF", "real_time_factor"}};

// A number shown with 4 significant digits; other text as it is.
std::string Shown(const std::string& text) {
  double v = 0.0;
  if (!FiniteNumber(text, &v)) return HtmlEscape(text);
  char out[32];
  std::snprintf(out, sizeof out, "%.4g", v);
  return out;
}

const char* RowClass(RunStatus s) {
  switch (s) {
    case RunStatus::kPassed:
      return "passed";
    case RunStatus::kExpectationFailed:
      return "expectation";
    case RunStatus::kError:
      return "error";
    case RunStatus::kMissing:
      break;
  }
  return "missing";
}

std::string Td(const std::string& html, bool text = false) {
  return std::string(text ? "<td class=\"t\">" : "<td>") + html + "</td>";
}

std::string Header(const SweepGrid& grid, const std::vector<RunOutcome>& outcomes) {
  const SweepTally t = Tally(outcomes);
  std::string h = "<h1>Sweep " + HtmlEscape(grid.name) + "</h1>\n<p class=\"tally\">";
  h += "<b>" + std::to_string(t.runs) + " runs</b><b>" + std::to_string(t.passed) + " passed</b>";
  const auto part = [&h](int n, const char* what) {
    h += std::string("<b") + (n > 0 ? " class=\"bad\"" : "") + ">" + std::to_string(n) + " " +
         what + "</b>";
  };
  part(t.expectation_failed, "expectation failed");
  part(t.errors, "errors");
  part(t.missing, "missing");
  h += "</p>\n<p>robot: " +
       (grid.robot.empty() ? "<i>testbed run's default</i>" : HtmlEscape(grid.robot)) +
       "; threads per run: " + std::to_string(grid.threads);
  if (!grid.swept_keys.empty()) {
    h += "; swept:";
    for (const std::string& k : grid.swept_keys) h += " <code>" + HtmlEscape(k) + "</code>";
  }
  if (!grid.constants.empty()) {
    h += "; fixed:";
    for (const auto& [k, v] : grid.constants)
      h += " <code>" + HtmlEscape(k) + "=" + HtmlEscape(v) + "</code>";
  }
  h += "</p>\n<p>The figures are those of <a href=\"summary.csv\">summary.csv</a> (deterministic "
       "for a given seed); wall s and RTF (real-time factor) are this machine's, also in "
       "<a href=\"timing.csv\">timing.csv</a>.</p>\n";
  return h;
}

std::string FailedCell(const RunOutcome& o) {
  std::string cell;
  for (const Expectation& e : o.expectations) {
    if (e.pass) continue;
    if (!cell.empty()) cell += "<br>";
    cell += HtmlEscape(e.name) + ": " + (e.value.empty() ? "none" : Shown(e.value)) + " (limit " +
            Shown(e.limit) + ")";
  }
  if (!o.note.empty() && o.status != RunStatus::kPassed)
    cell += (cell.empty() ? "" : "<br>") + std::string("<i>") + HtmlEscape(o.note) + "</i>";
  return cell;
}

// The paired comparison of the swept values (sweep_compare.hpp), in comparison.csv's order:
// each value's scenarios, then its "all" row in bold.
std::string ComparisonTable(const std::vector<PairedComparison>& comparisons) {
  if (comparisons.empty()) return "";
  std::string h =
      "<h2>Each swept value against the first, run by run</h2>\n<p>Paired by scenario, seed and "
      "the other swept values (<a href=\"comparison.csv\">comparison.csv</a>): the mean ATE of "
      "both, on how many pairs the value was lower, and the geometric mean of the per-run ATE "
      "ratios with its two-standard-error range (below 1: the value is better).</p>\n<table>\n"
      "<thead><tr><th>key</th><th>value</th><th>against</th><th>scenario</th><th>pairs</th>"
      "<th>ATE m</th><th>lower on</th><th>ratio</th><th>2 SE range</th><th>passed</th>"
      "<th>prec. 2</th><th>unpaired</th></tr></thead>\n<tbody>\n";
  const auto fixed = [](double v, int digits) {
    char out[32];
    std::snprintf(out, sizeof out, "%.*f", digits, v);
    return std::string(out);
  };
  for (const PairedComparison& c : comparisons) {
    const bool any = c.pairs > 0;
    h += std::string(c.overall ? "<tr class=\"all\">" : "<tr>") + Td(HtmlEscape(c.key), true) +
         Td(HtmlEscape(c.value), true) + Td(HtmlEscape(c.baseline), true) +
         Td(HtmlEscape(c.scenario), true) + Td(std::to_string(c.pairs)) +
         Td(any ? fixed(c.ate_baseline_mean_m, 3) + " &rarr; " + fixed(c.ate_mean_m, 3) : "") +
         Td(std::to_string(c.lower)) + Td(any ? fixed(c.ratio_geomean, 3) : "") +
         Td(c.ratio_range_valid ? fixed(c.ratio_low, 3) + "-" + fixed(c.ratio_high, 3) : "") +
         Td(std::to_string(c.passed_baseline) + " &rarr; " + std::to_string(c.passed)) +
         Td(c.precision_pairs > 0
                ? fixed(c.precision_baseline_mean, 3) + " &rarr; " + fixed(c.precision_mean, 3)
                : "") +
         Td(c.unpaired > 0 ? std::to_string(c.unpaired) : "") + "</tr>\n";
  }
  return h + "</tbody>\n</table>\n<h2>Every run</h2>\n";
}

}  // namespace

std::string HtmlEscape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string SweepIndexHtml(const SweepGrid& grid, const std::vector<RunOutcome>& outcomes,
                           const std::vector<PairedComparison>& comparisons) {
  std::string html =
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>sweep " +
      HtmlEscape(grid.name) + "</title>\n<style>\n" + kStyle + "</style>\n</head>\n<body>\n" +
      Header(grid, outcomes) + ComparisonTable(comparisons);
  html += "<table>\n<thead><tr><th>#</th><th>report</th><th>run</th><th>scenario</th><th>seed</th>";
  for (const std::string& k : grid.swept_keys) html += "<th>" + HtmlEscape(k) + "</th>";
  html += "<th>status</th><th>exit</th>";
  for (const Column& c : kColumns)
    html += std::string("<th title=\"") + c.key + "\">" + c.heading + "</th>";
  html += "<th>failed expectations</th>";
  for (const Column& c : kTimingColumns)
    html += std::string("<th title=\"") + c.key + "\">" + c.heading + "</th>";
  html += "<th>log</th></tr></thead>\n<tbody>\n";
  for (std::size_t i = 0; i < grid.runs.size() && i < outcomes.size(); ++i) {
    const SweepRun& run = grid.runs[i];
    const RunOutcome& o = outcomes[i];
    const std::string folder = "runs/" + HtmlEscape(run.name);
    html += std::string("<tr class=\"") + RowClass(o.status) + "\">" + Td(std::to_string(i + 1));
    html += Td(o.has_report ? "<a href=\"" + folder + "/report.png\"><img src=\"" + folder +
                                  "/report.png\" alt=\"report\" loading=\"lazy\"></a>"
                            : "",
               true);
    html += Td("<a href=\"" + folder + "/\">" + HtmlEscape(run.name) + "</a>", true);
    html += Td(HtmlEscape(run.scenario), true) + Td(std::to_string(run.seed));
    for (const std::string& k : grid.swept_keys) html += Td(HtmlEscape(SetValue(run, k)), true);
    html += Td(StatusText(o.status), true) + Td(HtmlEscape(o.exit_code));
    for (const Column& c : kColumns) html += Td(Shown(Metric(o, c.key)), c.text);
    html += "<td class=\"x\">" + FailedCell(o) + "</td>";
    for (const Column& c : kTimingColumns) html += Td(Shown(Metric(o, c.key)));
    html += Td(o.status == RunStatus::kMissing ? "" : "<a href=\"" + folder + "/log.txt\">log</a>");
    html += "</tr>\n";
  }
  return html + "</tbody>\n</table>\n</body>\n</html>\n";
}

}  // namespace testbed::cli
