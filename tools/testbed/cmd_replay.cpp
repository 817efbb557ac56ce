// `testbed replay`: runs the RBPF SLAM over a CARMEN log and writes the best particle's trajectory,
// its map (ROS map_server PGM + YAML) and run metrics, each file atomically.
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <memory>

#include "hal/atomic_file.hpp"
#include "hal/carmen_log.hpp"
#include "hal/grid_map_io.hpp"
#include "hal/options_text.hpp"
#include "hal/output_set.hpp"
#include "hal/text_number.hpp"
#include "hal/trajectory_io.hpp"
#include "slam/rbpf.hpp"
#include "tools/testbed/args.hpp"
#include "tools/testbed/commands.hpp"
#include "tools/testbed/run_report.hpp"
#include "tools/testbed/stop_signals.hpp"
#include "tools/testbed/update_reports.hpp"

namespace testbed::cli {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

}  // namespace

int RunReplay(int argc, char** argv) {
  Args args(
      "replay",
      "testbed replay --log FILE [--out DIR] [--particles N] [--seed S] [--threads T] "
      "[--every-scan] [--set key=value ...]",
      "Runs the RBPF SLAM on a CARMEN log (FLASER, ROBOTLASER1; the laser messages' odometry "
      "drives\nthe motion model) and writes DIR/trajectory.txt (the final best particle's path, "
      "`t x y theta`\nper processed scan), DIR/map.pgm + DIR/map.yaml (ROS map_server) and "
      "DIR/metrics.json.");
  args.AddOption("log", "CARMEN log to replay", "", true);
  args.AddOption("out", "output folder (created if missing)", "out/replay");
  args.AddOption("particles", "number of particles (overrides --set particles=...)");
  args.AddOption("seed", "seed of the filter's random streams", "1");
  args.AddOption("threads", "worker threads (results do not depend on it)", "2");
  args.AddFlag("every-scan", "process every scan (update_every_scan=true)");
  args.AddRepeated("set", "SLAM option key=value (slam/rbpf_options.hpp; GMapping aliases too)");
  args.AddOption("flaser-max-range", "metres: FLASER ranges at or above this are no return", "80");
  if (!args.Parse(argc, argv)) return args.exit_code();

  slam::RbpfOptions options;
  std::string error;
  unsigned long long seed = 0;
  int threads = 0;
  hal::CarmenReadOptions read_options;
  if (!args.GetUint64("seed", &seed) || !args.GetInt("threads", &threads) ||
      !args.GetDouble("flaser-max-range", &read_options.flaser_max_range))
    return 2;
  if (!hal::ApplyRbpfOptionAssignments(args.GetAll("set"), "--set", &options, &error)) {
    args.PrintError(error);
    return 2;
  }
  if (args.Has("particles") && !args.GetInt("particles", &options.particles)) return 2;
  if (args.Flag("every-scan")) options.update_every_scan = true;
  if (threads < 1 || !(read_options.flaser_max_range > 0)) {
    args.PrintError("--threads must be >= 1 and --flaser-max-range > 0");
    return 2;
  }
  if (!hal::ValidateRbpfOptions(options, &error)) {
    args.PrintError(error);
    return 2;
  }

  const std::string log_path = args.Get("log"), out = args.Get("out");
  const Clock::time_point read_start = Clock::now();
  hal::CarmenLog log;
  if (!hal::ReadCarmenLog(log_path, &log, &error, read_options)) {
    args.PrintError(error);
    return 1;
  }
  const double read_s = Seconds(Clock::now() - read_start);
  PrintLogWarnings(log.warnings);
  if (log.scans.empty()) {
    args.PrintError(log_path + ": no laser scans (FLASER or ROBOTLASER1) in " +
                    std::to_string(log.lines) + " lines");
    return 1;
  }
  // Outputs staged and committed as a set (hal/output_set.hpp), also when the run fails or is
  // stopped; the probe finds a full disk before the run.
  std::unique_ptr<hal::OutputSet> outputs =
      hal::OutputSet::Begin(out, "metrics.json", 16u << 20, &error);
  if (!outputs) {
    args.PrintError(error);
    return 1;
  }

  // Peak RSS before the filter exists (program, shared libraries, the log in memory): what the
  // filter adds is peak_rss_mb minus this.
  const double baseline_mb = PeakResidentMegabytes();
  std::vector<double> update_ms;
  std::vector<slam::UpdateReport> reports;
  std::vector<slam::StampedPose> trajectory;
  slam::ProbabilityGrid map;
  double run_s = 0.0, n_eff = 0.0;
  int processed = 0, resamplings = 0;
  std::string ended = "end of log", failure;
  StopWatcher stop(0.0, nullptr);  // Ctrl-C, SIGTERM, SIGHUP, SIGQUIT: stop and write
  try {
    slam::RbpfSlam slam(options, seed, threads);
    const Clock::time_point run_start = Clock::now();
    const std::size_t step = std::max<std::size_t>(1, log.scans.size() / 10);
    for (std::size_t i = 0; i < log.scans.size(); ++i) {
      if (stop.stop_requested()) {
        ended = "interrupted";
        break;
      }
      const Clock::time_point t0 = Clock::now();
      bool updated = false;
      try {
        updated = slam.AddScan(log.scans[i], log.scan_odometry[i]);
      } catch (const std::exception& e) {  // keep what was mapped up to the scan before
        failure = log_path + ": SLAM failed at scan " + std::to_string(i + 1) + ": " + e.what();
        ended = "error";
        break;
      }
      if (updated) update_ms.push_back(1e3 * Seconds(Clock::now() - t0));
      if (updated && slam.ProcessedScans() > 1) reports.push_back(slam.LastUpdate());
      if ((i + 1) % step == 0 || i + 1 == log.scans.size()) {
        std::fprintf(stderr, "testbed replay: %zu / %zu scans, %d updates, N_eff %.1f\n", i + 1,
                     log.scans.size(), slam.ProcessedScans(), slam.EffectiveSampleSize());
      }
    }
    trajectory = slam.BestTrajectory();
    if (slam.ProcessedScans() > 0) map = slam.BestMap();
    run_s = Seconds(Clock::now() - run_start);
    processed = slam.ProcessedScans();
    resamplings = slam.Resamplings();
    n_eff = slam.EffectiveSampleSize();
  } catch (const std::exception& e) {
    args.PrintError(std::string("SLAM failed: ") + e.what());
    return 1;
  }
  if (!failure.empty()) args.PrintError(failure);
  map = hal::GridOrOneUnknownCell(map);  // nothing mapped: the map files still exist

  double mean_ms = 0.0;
  for (const double ms : update_ms) mean_ms += ms;
  if (!update_ms.empty()) mean_ms /= static_cast<double>(update_ms.size());
  const double p95_ms = Percentile(update_ms, 0.95);
  const double peak_mb = PeakResidentMegabytes();
  using hal::FormatDouble;
  const std::string metrics =
      "{\n  \"log\": " + JsonString(log_path) +
      ",\n  \"particles\": " + std::to_string(options.particles) +
      ",\n  \"threads\": " + std::to_string(threads) + ",\n  \"seed\": " + std::to_string(seed) +
      ",\n  \"update_every_scan\": " + (options.update_every_scan ? "true" : "false") +
      ",\n  \"scans_read\": " + std::to_string(log.scans.size()) +
      ",\n  \"scans_processed\": " + std::to_string(processed) +
      ",\n  \"malformed_lines\": " + std::to_string(log.warnings.size()) +
      ",\n  \"read_seconds\": " + FormatDouble(read_s) +
      ",\n  \"wall_seconds\": " + FormatDouble(run_s) +
      ",\n  \"update_ms_mean\": " + FormatDouble(mean_ms) +
      ",\n  \"update_ms_p95\": " + FormatDouble(p95_ms) +
      ",\n  \"peak_rss_mb\": " + FormatDouble(peak_mb) +
      ",\n  \"baseline_rss_mb\": " + FormatDouble(baseline_mb) +
      ",\n  \"resamplings\": " + std::to_string(resamplings) +
      ",\n  \"final_n_eff\": " + FormatDouble(n_eff) + ",\n  " + UpdateReportsJson(reports) +
      ",\n  \"ended\": " + JsonString(ended) +
      (failure.empty() ? "" : ",\n  \"error\": " + JsonString(failure)) + "\n}\n";
  if (!outputs->Add("trajectory.txt", hal::FormatTrajectory(trajectory), &error) ||
      !outputs->Add("map.pgm", hal::FormatPgm(map), &error) ||
      !outputs->Add("map.yaml", hal::FormatMapYaml(map, "map.pgm"), &error) ||
      !outputs->Add("updates.csv", UpdateReportsCsv(reports), &error) ||
      !outputs->Add("metrics.json", metrics, &error) || !outputs->Commit(&error)) {
    args.PrintError(error);
    return 1;
  }
  std::fprintf(
      stderr,
      "testbed replay: %d of %zu scans processed in %.2f s (%.2f ms mean, %.2f ms p95 per "
      "update), peak %.0f MB -> %s/{trajectory.txt,map.pgm,map.yaml,updates.csv,metrics.json}\n",
      processed, log.scans.size(), run_s, mean_ms, p95_ms, peak_mb, out.c_str());
  return failure.empty() ? 0 : 1;
}

}  // namespace testbed::cli
