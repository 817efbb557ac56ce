#include "tools/testbed/mapping_run.hpp"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>

#include "hal/atomic_file.hpp"
#include "hal/grid_map_io.hpp"
#include "hal/output_set.hpp"
#include "hal/text_number.hpp"
#include "hal/trajectory_io.hpp"
#include "slam/random.hpp"
#include "tools/testbed/robot_factory.hpp"
#include "tools/testbed/run_report.hpp"
#include "tools/testbed/stop_signals.hpp"
#include "tools/testbed/update_reports.hpp"
#ifdef TESTBED_HAVE_SIM
#include "tools/testbed/report_image.hpp"
#endif

namespace testbed::cli {
namespace {

using Clock = std::chrono::steady_clock;

// Bytes written and deleted before a run, to find a full disk early: more than a run's outputs
// (a 1000 x 1000-cell map is 1 MB, report.png a few MB at most).
constexpr std::size_t kOutputProbeBytes = 16u << 20;
using hal::FormatDouble;

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

// |T p_est - p_gt| at the last associated pose.
double FinalError(const std::vector<slam::StampedPose>& truth,
                  const std::vector<slam::StampedPose>& estimate, const slam::Pose2& alignment) {
  const slam::Pose2 p = slam::Compose(alignment, estimate.back().pose);
  return std::hypot(p.x - truth.back().pose.x, p.y - truth.back().pose.y);
}

bool ScoreTrajectories(const hal::MappingResult& r, MappingRunFigures* f, std::string* note) {
  if (r.ground_truth.size() < 2) return false;
  slam::PoseAssociation pairs;
  std::string error;
  if (!slam::AssociateByIndex(r.ground_truth, r.trajectory, &pairs, &error) ||
      !slam::EvaluateTrajectory(r.ground_truth, r.trajectory, pairs, &f->slam, &error) ||
      !slam::AssociateByIndex(r.ground_truth, r.odometry, &pairs, &error) ||
      !slam::EvaluateTrajectory(r.ground_truth, r.odometry, pairs, &f->odometry, &error)) {
    *note = "cannot score the trajectory: " + error;
    return false;
  }
  f->final_error_m = FinalError(r.ground_truth, r.trajectory, f->slam.alignment);
  f->odometry_final_error_m = FinalError(r.ground_truth, r.odometry, f->odometry.alignment);
  return true;
}

// The progress line: on a terminal one line rewritten in place twice a second (simulated time,
// real-time factor, ETA); in a log a line every 10 s.
class Progress {
 public:
  Progress(std::string command, double expected_s)
      : command_(std::move(command)), expected_s_(expected_s), tty_(isatty(STDERR_FILENO) == 1) {}
  ~Progress() { Finish(); }
  void Update(long read, int processed, double sensor_s) {
    const Clock::time_point now = Clock::now();
    if (now - last_ < (tty_ ? std::chrono::milliseconds(500) : std::chrono::seconds(10))) return;
    last_ = now;
    const double wall = Seconds(now - start_);
    const double rtf = wall > 0 ? sensor_s / wall : 0.0;
    char eta[48] = "";
    if (expected_s_ > sensor_s && rtf > 0)
      std::snprintf(eta, sizeof(eta), ", ETA %.0f s", (expected_s_ - sensor_s) / rtf);
    char total[32] = "";
    if (expected_s_ > 0) std::snprintf(total, sizeof(total), " of ~%.0f", expected_s_);
    std::fprintf(stderr,
                 "%stestbed %s: %.1f%s s simulated, %.1fx real time%s, %ld scans, %d updates%s",
                 tty_ ? "\r" : "", command_.c_str(), sensor_s, total, rtf, eta, read, processed,
                 tty_ ? "\033[K" : "\n");
    shown_ = true;
  }
  void Finish() {
    if (tty_ && shown_) std::fprintf(stderr, "\n");
    shown_ = false;
  }

 private:
  std::string command_;
  double expected_s_;
  bool tty_;
  bool shown_ = false;
  Clock::time_point start_ = Clock::now(), last_ = Clock::now();
};

std::string TrajectoryMetrics(const MappingRunFigures& f) {
  if (!f.scored) return "";
  return ",\n  \"ate_rmse_m\": " + FormatDouble(f.slam.ate_rmse_m) +
         ",\n  \"ate_max_m\": " + FormatDouble(f.slam.ate_max_m) +
         ",\n  \"ate_rot_rmse_deg\": " + FormatDouble(f.slam.ate_rot_rmse_deg) +
         ",\n  \"final_error_m\": " + FormatDouble(f.final_error_m) +
         ",\n  \"odometry_ate_rmse_m\": " + FormatDouble(f.odometry.ate_rmse_m) +
         ",\n  \"odometry_final_error_m\": " + FormatDouble(f.odometry_final_error_m) +
         ",\n  \"rel_trans_mean_m\": " + FormatDouble(f.slam.rel_trans_mean_m) +
         ",\n  \"rel_rot_mean_deg\": " + FormatDouble(f.slam.rel_rot_mean_deg);
}

std::string MapMetrics(const MappingRunFigures& f) {
  if (!f.map_scored) return "";
  const slam::MapAccuracy& m = f.map;
  std::string json;
  for (const slam::ToleranceAccuracy& w : m.within) {
    const std::string k = std::to_string(w.tolerance_cells);
    json += ",\n  \"map_precision_" + k + "\": " + FormatDouble(w.precision) +
            ",\n  \"map_recall_" + k + "\": " + FormatDouble(w.recall);
  }
  return json + ",\n  \"map_free_agreement\": " + FormatDouble(m.free_agreement) +
         ",\n  \"map_cells\": {\"occupied\": " + std::to_string(m.estimated_occupied) +
         ", \"free\": " + std::to_string(m.estimated_free) +
         ", \"true_occupied\": " + std::to_string(m.truth_occupied) +
         ", \"true_occupied_seen_2\": " +
         std::to_string(m.within.size() > 1 ? m.within[1].truth_observed : 0) + "}";
}

}  // namespace

void AddMappingRunOptions(Args* args, const std::string& set_example) {
  args->AddOption("seed", "seed of the filter's and the simulation's random streams", "1");
  args->AddOption("duration", "seconds of sensor time to map; 0: until the stream ends", "0");
  args->AddOption("threads", "filter worker threads (results do not depend on it)", "2");
  args->AddRepeated("set", "override: section.key=value for the robot file (" + set_example +
                               "), or a SLAM option key=value (particles=50); paths relative to "
                               "the working directory");
  args->AddOption("watchdog", "seconds without a scan before the run is ended as hung; 0: never",
                  "60");
  args->AddOption("bad-stamps",
                  "a scan stamped before the previous one, or > 300 s after it: error (stop the "
                  "run) or drop (skip it, counted)",
                  "error");
}

bool ReadMappingRunOptions(const Args& args, MappingRunRequest* request) {
  unsigned long long seed = 1;
  if (!args.GetDouble("duration", &request->options.duration_s) || !args.GetUint64("seed", &seed) ||
      !args.GetInt("threads", &request->options.threads) ||
      !args.GetDouble("watchdog", &request->watchdog_s))
    return false;
  request->options.seed = request->seed = seed;
  if (!(request->options.duration_s >= 0) || request->options.threads < 1) {
    args.PrintError("--duration must be >= 0 and --threads >= 1");
    return false;
  }
  if (!(request->watchdog_s >= 0) || request->watchdog_s > 86400) {
    args.PrintError("--watchdog must be within 0 and 86400 s");
    return false;
  }
  const std::string policy = args.Get("bad-stamps");
  if (policy != "error" && policy != "drop") {
    args.PrintError("--bad-stamps must be error or drop, not '" + policy + "'");
    return false;
  }
  request->options.bad_stamps = policy == "drop" ? hal::MappingOptions::BadStamps::kDrop
                                                 : hal::MappingOptions::BadStamps::kError;
  return true;
}

void SeedSimulation(std::uint64_t seed, hal::RobotConfig* config, const std::string& command) {
  if (!config->has_sim) return;
  const YAML::Node& sim = config->sim;  // const access: a missing key is not inserted
  if (sim["seed"]) {
    std::fprintf(stderr,
                 "testbed %s: note: sim.seed %s (robot file or --set) seeds the simulation, "
                 "--seed %llu the filter\n",
                 command.c_str(), sim["seed"].Scalar().c_str(),
                 static_cast<unsigned long long>(seed));
    return;
  }
  // An update index the filter never reaches, so no filter stream shares the derived seed.
  constexpr std::uint64_t kSimulationStream = 0x8000'0000'0000'0051u;
  config->sim["seed"] = std::to_string(slam::DeriveStreamSeed(seed, kSimulationStream, 0));
}

int RunMappingAndWrite(const MappingRunRequest& request,
                       const std::function<std::string(const MappingRunFigures&)>& extra_metrics,
                       MappingRunFigures* figures) {
  const std::string tag = "testbed " + request.command + ": ";
  const Clock::time_point start = Clock::now();
  const hal::RobotConfig& config = request.config;
  const std::string& out = request.out;
  std::string error;
  // The outputs are staged and committed as a set (hal/output_set.hpp); the probe finds a full
  // disk now rather than after the run.
  std::unique_ptr<hal::OutputSet> outputs =
      hal::OutputSet::Begin(out, "metrics.json", kOutputProbeBytes, &error);
  if (!outputs) {
    std::fprintf(stderr, "%s%s\n", tag.c_str(), error.c_str());
    return 1;
  }
  // Before any device thread starts, so that they inherit the blocked signals. The watchdog writes
  // what it knows when a device or the filter hangs (the filter's state is not safe to read then).
  std::atomic<long> scans_so_far{0};
  StopWatcher stop(request.watchdog_s, [&](double stalled_s) {
    std::string e;
    hal::WriteFileAtomically(
        out + "/metrics.json",
        "{\n  \"command\": " + JsonString(request.command) +
            ",\n  \"seed\": " + std::to_string(request.seed) + ",\n  \"scans_read\": " +
            std::to_string(scans_so_far.load()) + ",\n  \"ended\": \"watchdog\",\n  \"error\": " +
            JsonString("no progress for " + std::to_string(static_cast<int>(stalled_s)) +
                       " s: a device or the filter hangs; trajectory and map not written") +
            "\n}\n",
        &e);
  });
  std::unique_ptr<Robot> robot = MakeRobot(config, &error);
  if (!robot) {
    std::fprintf(stderr, "%s%s\n", tag.c_str(), error.c_str());
    return 1;
  }
  std::fprintf(stderr, "%s%s\n", tag.c_str(), robot->Description().c_str());
  for (const std::string& note : robot->Notes())
    std::fprintf(stderr, "%snote: %s\n", tag.c_str(), note.c_str());

  Progress progress(request.command, request.expected_sensor_s);
  hal::MappingOptions options = request.options;
  options.progress = [&](long read, int processed, double sensor_s) {
    stop.Alive();
    scans_so_far = read;
    progress.Update(read, processed, sensor_s);
  };
  hal::MappingResult result;
  MappingRunFigures& f = *figures;
  f = MappingRunFigures{};
  stop.Alive();  // building the robot took its time
  f.ok = hal::RunMapping(
      &robot->scans(), config.slam, options, [&stop] { return stop.stop_requested(); }, &result,
      &f.error);
  progress.Finish();
  const bool interrupted = stop.stop_requested();
  f.ended = !f.ok            ? "error"
            : interrupted    ? "interrupted"
            : result.stopped ? "duration"
                             : "end of stream";
  if (!f.ok) std::fprintf(stderr, "%s%s\n", tag.c_str(), f.error.c_str());
  f.scans_read = result.scans_read;
  f.sensor_seconds = result.sensor_seconds;
  if (result.stamps_dropped > 0)
    std::fprintf(stderr, "%swarning: %ld scans dropped for an implausible stamp\n", tag.c_str(),
                 result.stamps_dropped);

  std::string note;
  f.scored = ScoreTrajectories(result, &f, &note);
  if (!note.empty()) std::fprintf(stderr, "%s%s\n", tag.c_str(), note.c_str());
  slam::ProbabilityGrid truth_grid;
  std::string grid_error;
  if (f.scored && result.map.width > 0 &&
      robot->GroundTruthGrid(config.slam.resolution, config.scan.band_min_z, config.scan.band_max_z,
                             &truth_grid, &grid_error)) {
    std::string map_error;
    f.map_scored =
        slam::EvaluateMapAccuracy(result.map, truth_grid, f.slam.alignment, {}, &f.map, &map_error);
    if (!f.map_scored)
      std::fprintf(stderr, "%scannot score the map: %s\n", tag.c_str(), map_error.c_str());
  } else if (!grid_error.empty()) {
    std::fprintf(stderr, "%scannot score the map: %s\n", tag.c_str(), grid_error.c_str());
  }
  if (result.map.width <= 0)
    std::fprintf(stderr,
                 "%snote: nothing was mapped (no scan had a return); map.pgm is one "
                 "unknown cell\n",
                 tag.c_str());

  const double mean_ms = result.update_ms.empty() ? 0.0 : [&] {
    double sum = 0.0;
    for (double v : result.update_ms) sum += v;
    return sum / static_cast<double>(result.update_ms.size());
  }();
  const double p95_ms = Percentile(result.update_ms, 0.95);
  f.wall_seconds = Seconds(Clock::now() - start);
  f.real_time_factor = f.wall_seconds > 0 ? result.sensor_seconds / f.wall_seconds : 0.0;
  const double loop_rtf =
      result.wall_seconds > 0 ? result.sensor_seconds / result.wall_seconds : 0.0;
  std::string metrics =
      "{\n  \"command\": " + JsonString(request.command) +
      ",\n  \"robot\": " + JsonString(config.path) +
      ",\n  \"backend\": " + JsonString(robot->Description()) +
      ",\n  \"particles\": " + std::to_string(config.slam.particles) +
      ",\n  \"threads\": " + std::to_string(options.threads) +
      ",\n  \"seed\": " + std::to_string(request.seed) +
      ",\n  \"scans_read\": " + std::to_string(result.scans_read) +
      ",\n  \"scans_processed\": " + std::to_string(result.scans_processed) +
      ",\n  \"images_skipped\": " + std::to_string(result.images_skipped) +
      ",\n  \"sensor_seconds\": " + FormatDouble(result.sensor_seconds) +
      ",\n  \"wall_seconds\": " + FormatDouble(f.wall_seconds) +
      ",\n  \"real_time_factor\": " + FormatDouble(f.real_time_factor) +
      ",\n  \"mapping_loop_real_time_factor\": " + FormatDouble(loop_rtf) +
      ",\n  \"update_ms_mean\": " + FormatDouble(mean_ms) +
      ",\n  \"update_ms_p95\": " + FormatDouble(p95_ms) +
      ",\n  \"peak_rss_mb\": " + FormatDouble(PeakResidentMegabytes()) +
      ",\n  \"resamplings\": " + std::to_string(result.resamplings) +
      ",\n  \"final_n_eff\": " + FormatDouble(result.final_n_eff) + ",\n  " +
      UpdateReportsJson(result.updates) +
      ",\n  \"stamps_dropped\": " + std::to_string(result.stamps_dropped) +
      ",\n  \"ended\": " + JsonString(f.ended) +
      (interrupted ? ",\n  \"signal\": " + JsonString(strsignal(stop.signal())) : "") +
      (f.ok ? "" : ",\n  \"error\": " + JsonString(f.error)) +
      ",\n  \"devices\": " + JsonString(robot->Summary()) + TrajectoryMetrics(f) + MapMetrics(f);
  if (extra_metrics) metrics += extra_metrics(f);
  metrics += "\n}\n";

  const bool truth = !result.ground_truth.empty();
  std::string write_error;
  const slam::ProbabilityGrid map = hal::GridOrOneUnknownCell(result.map);
  bool written =
      outputs->Add("trajectory.txt", hal::FormatTrajectory(result.trajectory), &write_error) &&
      outputs->Add("odometry.txt", hal::FormatTrajectory(result.odometry), &write_error) &&
      outputs->Add("trajectory.tum", hal::FormatTrajectoryTum(result.trajectory), &write_error) &&
      outputs->Add("odometry.tum", hal::FormatTrajectoryTum(result.odometry), &write_error) &&
      (!truth ||
       (outputs->Add("groundtruth.txt", hal::FormatTrajectory(result.ground_truth), &write_error) &&
        outputs->Add("groundtruth.tum", hal::FormatTrajectoryTum(result.ground_truth),
                     &write_error))) &&
      outputs->Add("map.pgm", hal::FormatPgm(map), &write_error) &&
      outputs->Add("map.yaml", hal::FormatMapYaml(map, "map.pgm"), &write_error) &&
      outputs->Add("updates.csv", UpdateReportsCsv(result.updates), &write_error);
#ifdef TESTBED_HAVE_SIM
  if (written && result.map.width > 0) {
    ReportImageInputs image;
    image.estimate_map = result.map;
    image.has_ground_truth = f.scored;
    if (f.map_scored) image.truth_map = truth_grid;
    image.estimate_to_truth = f.slam.alignment;
    image.odometry_to_truth = f.odometry.alignment;
    image.estimate = result.trajectory;
    image.odometry = result.odometry;
    if (f.scored) image.ground_truth = result.ground_truth;
    image.title_lines = {request.title};
    if (f.scored) {
      char line[160];
      std::snprintf(line, sizeof(line), "ATE %.3f m (odometry %.3f m), final error %.3f m",
                    f.slam.ate_rmse_m, f.odometry.ate_rmse_m, f.final_error_m);
      image.title_lines.push_back(line);
    }
    std::string png;
    written = EncodeReportImage(image, &png, &write_error) &&
              outputs->Add("report.png", png, &write_error);
  }
#endif
  written = written && outputs->Add("metrics.json", metrics, &write_error) &&
            outputs->Commit(&write_error);
  if (!written) {
    std::fprintf(stderr, "%s%s\n", tag.c_str(), write_error.c_str());
    return 1;
  }
  std::fprintf(stderr, "%s%s\n", tag.c_str(), robot->Summary().c_str());
  std::fprintf(stderr,
               "%s%d of %ld scans processed (%lld frames without image), %.1f s of sensor time in "
               "%.1f s (%.2fx real time), %.2f ms mean / %.2f ms p95 per update\n",
               tag.c_str(), result.scans_processed, result.scans_read,
               static_cast<long long>(result.images_skipped), result.sensor_seconds, f.wall_seconds,
               f.real_time_factor, mean_ms, p95_ms);
  if (f.scored)
    std::fprintf(stderr,
                 "%sATE RMSE %.3f m (max %.3f m, final %.3f m) vs ground truth; odometry alone "
                 "%.3f m (final %.3f m)\n",
                 tag.c_str(), f.slam.ate_rmse_m, f.slam.ate_max_m, f.final_error_m,
                 f.odometry.ate_rmse_m, f.odometry_final_error_m);
  if (f.map_scored && f.map.within.size() == 2)
    std::fprintf(stderr,
                 "%smap against the true walls: precision %.3f / %.3f, recall %.3f / %.3f "
                 "(within 1 / 2 cells), free space %.3f\n",
                 tag.c_str(), f.map.within[0].precision, f.map.within[1].precision,
                 f.map.within[0].recall, f.map.within[1].recall, f.map.free_agreement);
  std::fprintf(stderr,
               "%swrote %s/{trajectory,odometry%s}.{txt,tum}, map.pgm, map.yaml, "
               "updates.csv, %smetrics.json\n",
               tag.c_str(), out.c_str(), truth ? ",groundtruth" : "",
#ifdef TESTBED_HAVE_SIM
               result.map.width > 0 ? "report.png, " : ""
#else
               ""
#endif
  );
  if (result.scans_read == 0) {
    std::fprintf(stderr, "%sno scan was mapped%s\n", tag.c_str(),
                 f.ok ? " (the stream was empty)" : "");
    return 1;
  }
  return f.ok ? 0 : 1;
}

}  // namespace testbed::cli
