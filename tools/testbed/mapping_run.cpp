#include "tools/testbed/mapping_run.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <mutex>
#include <string>

#include "hal/output_set.hpp"
#include "hal/sim_section.hpp"
#include "hal/text_number.hpp"
#include "hal/try_lock.hpp"
#include "slam/random.hpp"
#include "tools/testbed/peer_scan_log.hpp"
#include "tools/testbed/robot_factory.hpp"
#include "tools/testbed/run_loops.hpp"
#include "tools/testbed/run_outputs.hpp"
#include "tools/testbed/run_report.hpp"
#include "tools/testbed/stop_signals.hpp"

namespace testbed::cli {
namespace {

using Clock = std::chrono::steady_clock;

// Bytes written and deleted before a run, to find a full disk early: more than a run's outputs
// (a 1000 x 1000-cell map is 1 MB, report.png a few MB at most).
constexpr std::size_t kOutputProbeBytes = 16u << 20;

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

// "testbed map: ", the prefix of every message of a run.
std::string Tag(const MappingRunRequest& request) { return "testbed " + request.command + ": "; }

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
    std::fprintf(
        stderr, "%stestbed %s: %.1f%s s of sensor time, %.1fx real time%s, %ld scans, %d updates%s",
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
                  "a scan stamped at or before the previous one, or > 300 s after it: error (stop "
                  "the run), drop (skip it, counted), keep (map it in the stream's order, "
                  "counted) or auto (keep for a CARMEN log, whose stamps are the logger's; error "
                  "otherwise)",
                  "auto");
  args->AddFlag("scans-log",
                "also write scans.clf: the scans the filter processed, with their odometry, as a "
                "CARMEN log, for a peer filter to map the same input (tools/bench-sim)");
}

bool ReadMappingRunOptions(const Args& args, MappingRunRequest* request) {
  unsigned long long seed = 1;
  if (!args.GetDouble("duration", &request->options.duration_s) || !args.GetUint64("seed", &seed) ||
      !args.GetInt("threads", &request->options.threads) ||
      !args.GetDouble("watchdog", &request->watchdog_s))
    return false;
  request->options.seed = request->seed = seed;
  request->scans_log = args.Flag("scans-log");
  if (!(request->options.duration_s >= 0) || request->options.threads < 1) {
    args.PrintError("--duration must be >= 0 and --threads >= 1");
    return false;
  }
  if (!(request->watchdog_s >= 0) || request->watchdog_s > 86400) {
    args.PrintError("--watchdog must be within 0 and 86400 s");
    return false;
  }
  const std::string policy = args.Get("bad-stamps");
  using Policy = hal::MappingOptions::BadStamps;
  request->bad_stamps_auto = policy == "auto";
  if (policy == "error" || policy == "auto") {
    request->options.bad_stamps = Policy::kError;
  } else if (policy == "drop") {
    request->options.bad_stamps = Policy::kDrop;
  } else if (policy == "keep") {
    request->options.bad_stamps = Policy::kKeep;
  } else {
    args.PrintError("--bad-stamps must be auto, error, drop or keep, not '" + policy + "'");
    return false;
  }
  return true;
}

void SeedSimulation(std::uint64_t seed, hal::RobotConfig* config, const std::string& command) {
  if (!config->has_sim) return;
  const YAML::Node& sim = config->sim->node;  // const access: a missing key is not inserted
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
  config->sim->node["seed"] = std::to_string(slam::DeriveStreamSeed(seed, kSimulationStream, 0));
}

namespace {

// The trajectory against the backend's ground truth and, where it knows its world, the map
// against the true walls (`*truth_grid`).
void ScoreRun(Robot* robot, const MappingRunRequest& request, const hal::MappingResult& result,
              MappingRunFigures* f, slam::ProbabilityGrid* truth_grid) {
  const std::string tag = Tag(request);
  const hal::RobotConfig& config = request.config;
  std::string note;
  f->scored = ScoreTrajectories(result, f, &note);
  if (!note.empty()) std::fprintf(stderr, "%s%s\n", tag.c_str(), note.c_str());
  std::string grid_error;
  if (f->scored && result.map.width > 0 &&
      robot->GroundTruthGrid(config.slam.map.resolution, config.scan.band_min_z,
                             config.scan.band_max_z, truth_grid, &grid_error)) {
    std::string map_error;
    // Within one and two cells (the scores), and within kFarWallM (FarOccupiedCells).
    slam::MapAccuracyOptions accuracy;
    accuracy.tolerances_cells = {
        1, 2, std::max(1, static_cast<int>(std::lround(kFarWallM / config.slam.map.resolution)))};
    f->map_scored = slam::EvaluateMapAccuracy(result.map, *truth_grid, f->slam.alignment, accuracy,
                                              &f->map, &map_error);
    if (!f->map_scored)
      std::fprintf(stderr, "%scannot score the map: %s\n", tag.c_str(), map_error.c_str());
  } else if (!grid_error.empty()) {
    std::fprintf(stderr, "%scannot score the map: %s\n", tag.c_str(), grid_error.c_str());
  }
}

// What is written when the run hangs (StopWatcher): no progress for `stalled_s` (the watchdog,
// `signal` 0) or no stop within the grace after `signal`. The outputs are what was mapped so far
// (the filter's state if it waits for a hung device, else its last snapshot), a complete set
// without report.png, "ended" "watchdog" or "interrupted". Runs on the watcher's thread; `shared`
// guards the outputs and the backend's description against the main thread.
struct WatchdogShared {
  std::mutex mutex;
  std::string backend = "(not built yet)";
  double baseline_mb = 0.0;
};

void WriteAfterHang(const MappingRunRequest& request, double stalled_s, int signal,
                    hal::LiveMapping* live, hal::OutputSet* outputs, WatchdogShared* shared) {
  const std::string tag = Tag(request);
  std::unique_lock<std::mutex> lock(shared->mutex, std::defer_lock);
  if (!hal::TryLockFor(&lock, std::chrono::seconds(2)))
    return;  // the run is writing its own outputs
  hal::MappingResult partial;
  bool from_snapshot = false;
  const bool mapped = live->Read(std::chrono::seconds(1), &partial, &from_snapshot);
  MappingRunFigures f;
  f.ended = signal != 0 ? "interrupted" : "watchdog";
  const std::string why =
      signal != 0 ? std::string("the run did not stop within its grace after ") + strsignal(signal)
                  : "no progress for " + std::to_string(static_cast<int>(stalled_s)) + " s";
  f.error = why + ": a device or the filter hangs; " +
            (!mapped         ? std::string("nothing was mapped")
             : from_snapshot ? "the outputs are the filter's snapshot after scan " +
                                   std::to_string(partial.scans_read) + " (it hangs in an update)"
                             : "the outputs are what was mapped up to scan " +
                                   std::to_string(partial.scans_read));
  f.scans_read = partial.scans_read;
  f.sensor_seconds = partial.sensor_seconds;
  std::string note;
  f.scored = ScoreTrajectories(partial, &f, &note);
  const std::string metrics =
      MetricsJson(request, shared->backend, "not read: the run hung", partial, f,
                  shared->baseline_mb, signal != 0 ? strsignal(signal) : "") +
      "\n}\n";
  std::string error;
  if (!StageOutputs(partial, "", metrics, outputs, &error)) {
    std::fprintf(stderr, "%s%s\n", tag.c_str(), error.c_str());
    return;
  }
  std::fprintf(stderr, "%s%s -> %s\n", tag.c_str(), f.error.c_str(), request.out.c_str());
}

// Builds the robot and tells the watchdog its description and the memory before the filter;
// null (after printing why) when it cannot be built.
std::unique_ptr<Robot> BuildRobot(const MappingRunRequest& request, WatchdogShared* shared) {
  const std::string tag = Tag(request);
  std::string error;
  std::unique_ptr<Robot> robot = MakeRobot(request.config, &error);
  if (!robot) {
    std::fprintf(stderr, "%s%s\n", tag.c_str(), error.c_str());
    return nullptr;
  }
  {
    std::lock_guard<std::mutex> guard(shared->mutex);
    shared->backend = robot->Description();
    shared->baseline_mb = PeakResidentMegabytes();  // before the filter exists
  }
  std::fprintf(stderr, "%s%s\n", tag.c_str(), robot->Description().c_str());
  for (const std::string& note : robot->Notes())
    std::fprintf(stderr, "%snote: %s\n", tag.c_str(), note.c_str());
  return robot;
}

// How the run ended, in `f`, with the error and the warnings about dropped or kept scans.
void RecordTheEnd(const std::string& tag, const hal::MappingResult& result,
                  const hal::MappingOptions& options, bool interrupted, MappingRunFigures* f) {
  f->ended = !f->ok           ? "error"
             : interrupted    ? "interrupted"
             : result.stopped ? "duration"
                              : "end of stream";
  if (!f->ok) std::fprintf(stderr, "%s%s\n", tag.c_str(), f->error.c_str());
  f->scans_read = result.scans_read;
  f->sensor_seconds = result.sensor_seconds;
  if (result.stamps_dropped > 0)
    std::fprintf(stderr, "%swarning: %ld scans dropped for an implausible stamp\n", tag.c_str(),
                 result.stamps_dropped);
  if (result.stamps_out_of_order > 0)
    std::fprintf(stderr,
                 "%swarning: %ld scans stamped at or before the scan before them, or more than "
                 "%.0f s after it: mapped in the stream's order (--bad-stamps keep)\n",
                 tag.c_str(), result.stamps_out_of_order, options.max_stamp_gap_s);
  if (result.map.width <= 0)
    std::fprintf(stderr,
                 "%snote: nothing was mapped (no scan had a return); map.pgm is one "
                 "unknown cell\n",
                 tag.c_str());
}

}  // namespace

int RunMappingAndWrite(const MappingRunRequest& request,
                       const std::function<std::string(const MappingRunFigures&)>& extra_metrics,
                       MappingRunFigures* figures) {
  const std::string tag = Tag(request);
  const Clock::time_point start = Clock::now();
  std::string error;
  // The outputs are staged and committed as a set (hal/output_set.hpp); the probe finds a full
  // disk now rather than after the run.
  std::unique_ptr<hal::OutputSet> outputs =
      hal::OutputSet::Begin(request.out, "metrics.json", kOutputProbeBytes, &error);
  if (!outputs) {
    std::fprintf(stderr, "%s%s\n", tag.c_str(), error.c_str());
    return 1;
  }
  // Before any device thread starts, so that they inherit the blocked signals.
  hal::LiveMapping live;
  WatchdogShared shared;
  StopWatcher stop(request.watchdog_s, [&](double stalled_s, int signal) {
    WriteAfterHang(request, stalled_s, signal, &live, outputs.get(), &shared);
  });
  std::unique_ptr<Robot> robot = BuildRobot(request, &shared);
  if (!robot) return 1;
  const std::string backend = shared.backend;
  const double baseline_mb = shared.baseline_mb;

  Progress progress(request.command, request.expected_sensor_s);
  hal::MappingOptions options = request.options;
  if (request.bad_stamps_auto) options.bad_stamps = robot->AutoBadStamps();
  options.live = &live;
  options.progress = [&](long read, int processed, double sensor_s) {
    stop.Alive();
    progress.Update(read, processed, sensor_s);
  };
  const RunLoops loops(request.config, robot.get(), &options);  // color loop closure
  PeerScanLog peer_log;
  if (request.scans_log) options.on_update = [&](const hal::ScanReading& r) { peer_log.Add(r); };
  hal::MappingResult result;
  MappingRunFigures& f = *figures;
  f = MappingRunFigures{};
  stop.Alive();  // building the robot took its time
  f.ok = hal::RunMapping(
      &robot->scans(), request.config.slam, options, [&stop] { return stop.stop_requested(); },
      &result, &f.error);
  stop.Disarm();  // no device read or update from here on
  progress.Finish();
  const bool interrupted = stop.stop_requested();
  RecordTheEnd(tag, result, options, interrupted, &f);

  slam::ProbabilityGrid truth_grid;
  ScoreRun(robot.get(), request, result, &f, &truth_grid);
  loops.Score(&f);
  f.wall_seconds = Seconds(Clock::now() - start);
  f.real_time_factor = f.wall_seconds > 0 ? result.sensor_seconds / f.wall_seconds : 0.0;
  const std::string devices = robot->Summary();
  std::lock_guard<std::mutex> guard(shared.mutex);  // not with the watchdog's writes
  std::string metrics = MetricsJson(request, backend, devices, result, f, baseline_mb,
                                    interrupted ? strsignal(stop.signal()) : "");
  std::string png, write_error;
  const bool loops_out = loops.Output(tag, &metrics, outputs.get(), &write_error);
  if (extra_metrics) metrics += extra_metrics(f);
  metrics += "\n}\n";
  if (!loops_out || (request.scans_log && !peer_log.Stage(outputs.get(), &write_error)) ||
      !ReportPng(request, result, f, truth_grid, &png, &write_error) ||
      !StageOutputs(result, png, metrics, outputs.get(), &write_error)) {
    std::fprintf(stderr, "%s%s\n", tag.c_str(), write_error.c_str());
    return 1;
  }
  PrintRunSummary(tag, devices, result, f, !png.empty(), request.out);
  if (result.scans_read == 0) {
    std::fprintf(stderr, "%sno scan was mapped%s\n", tag.c_str(),
                 f.ok ? " (the stream was empty)" : "");
    return 1;
  }
  return f.ok ? 0 : 1;
}

bool FarOccupiedCells(const MappingRunFigures& f, std::int64_t* cells) {
  if (!f.map_scored || f.map.within.size() < 3) return false;
  *cells = f.map.estimated_occupied - f.map.within[2].matched_occupied;
  return true;
}

}  // namespace testbed::cli
