// Small helpers the run commands (`testbed replay`, `testbed map`) share for their metrics.json.
#pragma once

#include <string>
#include <vector>

namespace testbed::cli {

/// Peak resident memory of this process so far, in megabytes (getrusage; Linux reports kilobytes).
double PeakResidentMegabytes();

/// Nearest-rank percentile of `values`, q in [0, 1]; 0 for an empty list.
double Percentile(std::vector<double> values, double q);

/// `text` as a JSON string literal (quotes, backslashes and control characters escaped).
std::string JsonString(const std::string& text);

}  // namespace testbed::cli
