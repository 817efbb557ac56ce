// The outputs of a mapping run (tools/testbed/mapping_run.hpp), one schema for `testbed map`,
// `run` and `replay`: metrics.json, the trajectories, the map, updates.csv and report.png, staged
// and committed as a set (hal/output_set.hpp), and the summary printed at the end.
#pragma once

#include <string>

#include "hal/mapping_loop.hpp"
#include "hal/output_set.hpp"
#include "tools/testbed/mapping_run.hpp"

namespace testbed::cli {

/// ms per filter update: mean and 95th percentile.
struct UpdateTimes {
  double mean_ms = 0.0, p95_ms = 0.0;
};
UpdateTimes TimesOf(const hal::MappingResult& r);

/// metrics.json without its closing "\n}\n" (the caller may append members). `backend`: the
/// robot's description; `devices`: its summary; `baseline_mb`: peak RSS before the filter existed
/// (MB); `signal`: the stop signal's name, or empty.
std::string MetricsJson(const MappingRunRequest& request, const std::string& backend,
                        const std::string& devices, const hal::MappingResult& result,
                        const MappingRunFigures& f, double baseline_mb, const std::string& signal);

/// Stages every output (trajectory, odometry and ground truth as .txt and .tum, map.pgm + map.yaml,
/// updates.csv, report.png when `png` is not empty, metrics.json last) and commits the set.
bool StageOutputs(const hal::MappingResult& result, const std::string& png,
                  const std::string& metrics, hal::OutputSet* outputs, std::string* error);

/// report.png as PNG bytes in `*png` (empty without the simulation's OpenCV or without a map);
/// `truth_grid` is drawn when f.map_scored. False with `*error` when encoding fails.
bool ReportPng(const MappingRunRequest& request, const hal::MappingResult& result,
               const MappingRunFigures& f, const slam::ProbabilityGrid& truth_grid,
               std::string* png, std::string* error);

/// The lines printed at the end of a run: devices, scans and speed, ATE, map accuracy, files.
void PrintRunSummary(const std::string& tag, const std::string& devices,
                     const hal::MappingResult& result, const MappingRunFigures& f, bool png,
                     const std::string& out);

}  // namespace testbed::cli
