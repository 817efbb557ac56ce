#include "tools/testbed/run_outputs.hpp"

#include <cstdint>
#include <cstdio>
#include <string>

#include "hal/grid_map_io.hpp"
#include "hal/text_number.hpp"
#include "hal/trajectory_io.hpp"
#include "tools/testbed/run_report.hpp"
#include "tools/testbed/update_reports.hpp"
#ifdef TESTBED_HAVE_SIM
#include "tools/testbed/report_image.hpp"
#endif

namespace testbed::cli {
namespace {

using hal::FormatDouble;

std::string TrajectoryMetrics(const MappingRunFigures& f) {
  if (!f.scored) return "";
  return ",\n  \"ate_rmse_m\": " + FormatDouble(f.slam.ate_rmse_m) +
         ",\n  \"ate_max_m\": " + FormatDouble(f.slam.ate_max_m) +
         ",\n  \"ate_rot_rmse_deg\": " + FormatDouble(f.slam.ate_rot_rmse_deg) +
         ",\n  \"final_error_m\": " + FormatDouble(f.final_error_m) +
         ",\n  \"odometry_ate_rmse_m\": " + FormatDouble(f.odometry.ate_rmse_m) +
         ",\n  \"odometry_final_error_m\": " + FormatDouble(f.odometry_final_error_m) +
         ",\n  \"rel_trans_mean_m\": " + FormatDouble(f.slam.rel_trans_mean_m) +
         ",\n  \"rel_rot_mean_deg\": " + FormatDouble(f.slam.rel_rot_mean_deg) +
         ",\n  \"along_track_scale_error\": " + FormatDouble(f.slam.along_track_scale_error) +
         ",\n  \"odometry_along_track_scale_error\": " +
         FormatDouble(f.odometry.along_track_scale_error);
}

std::string MapMetrics(const MappingRunFigures& f) {
  if (!f.map_scored) return "";
  const slam::MapAccuracy& m = f.map;
  std::string json;
  for (std::size_t i = 0; i < m.within.size() && i < 2; ++i) {
    const slam::ToleranceAccuracy& w = m.within[i];
    const std::string k = std::to_string(w.tolerance_cells);
    json += ",\n  \"map_precision_" + k + "\": " + FormatDouble(w.precision) +
            ",\n  \"map_recall_" + k + "\": " + FormatDouble(w.recall);
  }
  std::int64_t far_cells = 0;
  if (FarOccupiedCells(f, &far_cells)) {
    json += ",\n  \"map_precision_0.5m\": " + FormatDouble(m.within[2].precision) +
            ",\n  \"map_occupied_beyond_0.5m\": " + std::to_string(far_cells);
  }
  return json + ",\n  \"map_free_agreement\": " + FormatDouble(m.free_agreement) +
         ",\n  \"map_cells\": {\"occupied\": " + std::to_string(m.estimated_occupied) +
         ", \"free\": " + std::to_string(m.estimated_free) +
         ", \"true_occupied\": " + std::to_string(m.truth_occupied) +
         ", \"true_occupied_seen_2\": " +
         std::to_string(m.within.size() > 1 ? m.within[1].truth_observed : 0) + "}";
}

}  // namespace

UpdateTimes TimesOf(const hal::MappingResult& r) {
  UpdateTimes t;
  for (const double v : r.update_ms) t.mean_ms += v;
  if (!r.update_ms.empty()) t.mean_ms /= static_cast<double>(r.update_ms.size());
  t.p95_ms = Percentile(r.update_ms, 0.95);
  return t;
}

// metrics.json without its closing brace (the caller may append members). `signal`: the stop
// signal's name, or empty.
std::string MetricsJson(const MappingRunRequest& request, const std::string& backend,
                        const std::string& devices, const hal::MappingResult& result,
                        const MappingRunFigures& f, double baseline_mb, const std::string& signal) {
  const UpdateTimes times = TimesOf(result);
  const double loop_rtf =
      result.wall_seconds > 0 ? result.sensor_seconds / result.wall_seconds : 0.0;
  return "{\n  \"command\": " + JsonString(request.command) +
         ",\n  \"robot\": " + JsonString(request.config.path) +
         ",\n  \"backend\": " + JsonString(backend) +
         ",\n  \"particles\": " + std::to_string(request.config.slam.particles) +
         ",\n  \"threads\": " + std::to_string(request.options.threads) +
         ",\n  \"seed\": " + std::to_string(request.seed) + ",\n  \"update_every_scan\": " +
         (request.config.slam.update.every_scan ? "true" : "false") +
         ",\n  \"scans_read\": " + std::to_string(result.scans_read) +
         ",\n  \"scans_processed\": " + std::to_string(result.scans_processed) +
         ",\n  \"images_skipped\": " + std::to_string(result.images_skipped) +
         ",\n  \"sensor_seconds\": " + FormatDouble(result.sensor_seconds) +
         ",\n  \"wall_seconds\": " + FormatDouble(f.wall_seconds) +
         ",\n  \"mapping_wall_seconds\": " + FormatDouble(result.wall_seconds) +
         ",\n  \"real_time_factor\": " + FormatDouble(f.real_time_factor) +
         ",\n  \"mapping_loop_real_time_factor\": " + FormatDouble(loop_rtf) +
         ",\n  \"update_ms_mean\": " + FormatDouble(times.mean_ms) +
         ",\n  \"update_ms_p95\": " + FormatDouble(times.p95_ms) +
         ",\n  \"peak_rss_mb\": " + FormatDouble(PeakResidentMegabytes()) +
         ",\n  \"baseline_rss_mb\": " + FormatDouble(baseline_mb) +
         ",\n  \"resamplings\": " + std::to_string(result.resamplings) +
         ",\n  \"final_n_eff\": " + FormatDouble(result.final_n_eff) + ",\n  " +
         UpdateReportsJson(result.updates) +
         ",\n  \"stamps_dropped\": " + std::to_string(result.stamps_dropped) +
         ",\n  \"stamps_out_of_order\": " + std::to_string(result.stamps_out_of_order) +
         ",\n  \"ended\": " + JsonString(f.ended) +
         (signal.empty() ? "" : ",\n  \"signal\": " + JsonString(signal)) +
         (f.ok ? "" : ",\n  \"error\": " + JsonString(f.error)) +
         ",\n  \"devices\": " + JsonString(devices) + TrajectoryMetrics(f) + MapMetrics(f);
}

// Every output but report.png (`png`, added when not empty), metrics.json last, committed as a set.
bool StageOutputs(const hal::MappingResult& result, const std::string& png,
                  const std::string& metrics, hal::OutputSet* outputs, std::string* error) {
  const bool truth = !result.ground_truth.empty();
  const slam::ProbabilityGrid map = hal::GridOrOneUnknownCell(result.map);
  return outputs->Add("trajectory.txt", hal::FormatTrajectory(result.trajectory), error) &&
         outputs->Add("odometry.txt", hal::FormatTrajectory(result.odometry), error) &&
         outputs->Add("trajectory.tum", hal::FormatTrajectoryTum(result.trajectory), error) &&
         outputs->Add("odometry.tum", hal::FormatTrajectoryTum(result.odometry), error) &&
         (!truth ||
          (outputs->Add("groundtruth.txt", hal::FormatTrajectory(result.ground_truth), error) &&
           outputs->Add("groundtruth.tum", hal::FormatTrajectoryTum(result.ground_truth),
                        error))) &&
         outputs->Add("map.pgm", hal::FormatPgm(map), error) &&
         outputs->Add("map.yaml", hal::FormatMapYaml(map, "map.pgm"), error) &&
         outputs->Add("updates.csv", UpdateReportsCsv(result.updates), error) &&
         (png.empty() || outputs->Add("report.png", png, error)) &&
         outputs->Add("metrics.json", metrics, error) && outputs->Commit(error);
}

// report.png (empty without the simulation's OpenCV or without a map); false with `*error`.
bool ReportPng(const MappingRunRequest& request, const hal::MappingResult& result,
               const MappingRunFigures& f, const slam::ProbabilityGrid& truth_grid,
               std::string* png, std::string* error) {
  png->clear();
#ifdef TESTBED_HAVE_SIM
  if (result.map.width <= 0) return true;
  ReportImageInputs image;
  image.estimate_map = result.map;
  image.has_ground_truth = f.scored;
  if (f.map_scored) {
    image.truth_map = truth_grid;
    for (const slam::ToleranceAccuracy& t : f.map.within) {
      if (t.tolerance_cells == 2) image.off_wall_cells = t.unmatched_cells;
    }
  }
  image.estimate_to_truth = f.slam.alignment;
  image.odometry_to_truth = f.odometry.alignment;
  image.estimate = result.trajectory;
  image.odometry = result.odometry;
  if (f.scored) image.ground_truth = result.ground_truth;
  for (const MappingRunFigures::UsedLoop& l : f.used_loops)
    image.loops.push_back({l.from_stamp_ns, l.to_stamp_ns, l.scored && !l.correct});
  image.title_lines = {request.title};
  if (f.scored) {
    char line[160];
    std::snprintf(line, sizeof(line), "ATE %.3f m (odometry %.3f m), final error %.3f m",
                  f.slam.ate_rmse_m, f.odometry.ate_rmse_m, f.final_error_m);
    image.title_lines.push_back(line);
  }
  return EncodeReportImage(image, png, error);
#else
  (void)request, (void)result, (void)f, (void)truth_grid, (void)error;
  return true;
#endif
}

void PrintRunSummary(const std::string& tag, const std::string& devices,
                     const hal::MappingResult& result, const MappingRunFigures& f, bool png,
                     const std::string& out) {
  const UpdateTimes times = TimesOf(result);
  std::fprintf(stderr, "%s%s\n", tag.c_str(), devices.c_str());
  std::fprintf(stderr,
               "%s%d of %ld scans processed (%lld frames without image), %.1f s of sensor time in "
               "%.1f s (%.2fx real time), %.2f ms mean / %.2f ms p95 per update\n",
               tag.c_str(), result.scans_processed, result.scans_read,
               static_cast<long long>(result.images_skipped), result.sensor_seconds, f.wall_seconds,
               f.real_time_factor, times.mean_ms, times.p95_ms);
  if (f.scored)
    std::fprintf(stderr,
                 "%sATE RMSE %.3f m (max %.3f m, final %.3f m) vs ground truth; odometry alone "
                 "%.3f m (final %.3f m)\n",
                 tag.c_str(), f.slam.ate_rmse_m, f.slam.ate_max_m, f.final_error_m,
                 f.odometry.ate_rmse_m, f.odometry_final_error_m);
  std::int64_t far_cells = 0;
  if (FarOccupiedCells(f, &far_cells))
    std::fprintf(stderr,
                 "%smap against the true walls: precision %.3f / %.3f, recall %.3f / %.3f "
                 "(within 1 / 2 cells), free space %.3f; occupied cells over 0.5 m from every "
                 "true wall: %lld\n",
                 tag.c_str(), f.map.within[0].precision, f.map.within[1].precision,
                 f.map.within[0].recall, f.map.within[1].recall, f.map.free_agreement,
                 static_cast<long long>(far_cells));
  std::fprintf(stderr,
               "%swrote %s/{trajectory,odometry%s}.{txt,tum}, map.pgm, map.yaml, updates.csv, "
               "%smetrics.json\n",
               tag.c_str(), out.c_str(), result.ground_truth.empty() ? "" : ",groundtruth",
               png ? "report.png, " : "");
}

}  // namespace testbed::cli
