// DIR/index.html of a sweep: one self-contained page (inline CSS, no script, relative links) with
// the sweep's name, run count and tally, the paired comparison of the swept values when option
// values are swept (sweep_compare.hpp), then a table of every run: report.png thumbnail, swept
// values, status, the summary.csv figures, failed expectations (value vs limit), timing and the
// log.
#pragma once

#include <string>
#include <vector>

#include "tools/testbed/sweep_spec.hpp"
#include "tools/testbed/sweep_summary.hpp"

namespace testbed::cli {

/// The page; links are relative to DIR (runs/NAME/report.png, runs/NAME/log.txt). `comparisons`:
/// CompareSweptValues of the same grid and outcomes (no comparison table when empty).
std::string SweepIndexHtml(const SweepGrid& grid, const std::vector<RunOutcome>& outcomes,
                           const std::vector<PairedComparison>& comparisons);

/// `text` with &, <, >, " and ' escaped for HTML text and attribute values.
std::string HtmlEscape(const std::string& text);

}  // namespace testbed::cli
