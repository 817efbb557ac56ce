// Small helpers the commands share: metrics.json figures (`testbed replay`, `testbed map`), the
// CARMEN reader's warnings (`testbed replay`, `testbed consistency`).
#pragma once

#include <string>
#include <vector>

namespace testbed::cli {

/// Peak resident memory of this process so far, in megabytes (getrusage; Linux reports kilobytes).
double PeakResidentMegabytes();

/// Nearest-rank percentile of `values`, q in [0, 1]; 0 for an empty list.
double Percentile(std::vector<double> values, double q);

/// Prints the first 10 of a log reader's warnings ("file:line: ...") to stderr, then how many more.
void PrintLogWarnings(const std::vector<std::string>& warnings);

/// `text` as a JSON string literal (quotes, backslashes and control characters escaped).
std::string JsonString(const std::string& text);

}  // namespace testbed::cli
