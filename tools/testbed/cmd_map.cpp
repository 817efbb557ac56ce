// `testbed map`: maps live from whatever a robot file names (simulation, real robot, recording,
// CARMEN log) with the same loop (hal/mapping_loop.hpp) and writes the trajectory, the map and the
// run's figures, plus the ground truth and the ATE when the backend knows the true poses.
#include <signal.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "hal/atomic_file.hpp"
#include "hal/grid_map_io.hpp"
#include "hal/mapping_loop.hpp"
#include "hal/robot_config.hpp"
#include "hal/text_number.hpp"
#include "hal/trajectory_io.hpp"
#include "slam/trajectory_eval.hpp"
#include "tools/testbed/args.hpp"
#include "tools/testbed/commands.hpp"
#include "tools/testbed/robot_factory.hpp"
#include "tools/testbed/run_report.hpp"
#include "tools/testbed/stop_signals.hpp"
#include "tools/testbed/update_reports.hpp"

namespace testbed::cli {
namespace {

struct Scores {
  bool known = false;
  slam::TrajectoryErrors slam, odometry;
};

Scores Score(const hal::MappingResult& r, std::string* note) {
  Scores s;
  if (r.ground_truth.size() < 2) return s;
  slam::PoseAssociation pairs;
  std::string error;
  if (!slam::AssociateByIndex(r.ground_truth, r.trajectory, &pairs, &error) ||
      !slam::EvaluateTrajectory(r.ground_truth, r.trajectory, pairs, &s.slam, &error) ||
      !slam::AssociateByIndex(r.ground_truth, r.odometry, &pairs, &error) ||
      !slam::EvaluateTrajectory(r.ground_truth, r.odometry, pairs, &s.odometry, &error)) {
    *note = "cannot score the trajectory: " + error;
    return s;
  }
  s.known = true;
  return s;
}

}  // namespace

int RunMap(int argc, char** argv) {
  Args args(
      "map",
      "testbed map --robot ROBOT.yaml [--out DIR] [--duration S] [--seed S] [--threads T] "
      "[--set key=value ...]",
      "Maps from the devices the robot file names (robots/*.yaml: simulation, Xtion + Kobuki, the\n"
      "Kobuki emulator, a recording or a CARMEN log) and writes DIR/trajectory.txt (the final\n"
      "best particle's path, `t x y theta` per processed scan), DIR/map.pgm + DIR/map.yaml (ROS\n"
      "map_server), DIR/odometry.txt (the odometry at those scans) and DIR/metrics.json; when the\n"
      "backend knows the true poses, DIR/groundtruth.txt and the ATE. Ctrl-C ends the run and\n"
      "still writes everything.");
  args.AddOption("robot", "robot file (robots/*.yaml)", "", true);
  args.AddOption("out", "output folder (created if missing)", "out/map");
  args.AddOption("duration", "seconds of sensor time to map; 0: until the stream ends", "0");
  args.AddOption("seed", "seed of the filter's random streams", "1");
  args.AddOption("threads", "filter worker threads (results do not depend on it)", "2");
  args.AddRepeated("set",
                   "override: section.key=value for the robot file (scan.beams=90), or a SLAM "
                   "option key=value (particles=50)");
  if (!args.Parse(argc, argv)) return args.exit_code();
  hal::MappingOptions options;
  unsigned long long seed = 1;
  if (!args.GetDouble("duration", &options.duration_s) || !args.GetUint64("seed", &seed) ||
      !args.GetInt("threads", &options.threads))
    return 2;
  options.seed = seed;
  if (!(options.duration_s >= 0) || options.threads < 1) {
    args.PrintError("--duration must be >= 0 and --threads >= 1");
    return 2;
  }
  hal::RobotConfig config;
  std::string error;
  if (!hal::LoadRobotConfig(args.Get("robot"), args.GetAll("set"), &config, &error)) {
    args.PrintError(error);
    return 2;
  }
  const std::string out = args.Get("out");
  if (!hal::MakeDirectories(out, &error)) {
    args.PrintError(error);
    return 1;
  }

  BlockStopSignals();  // before any device thread starts, so they inherit the mask
  std::unique_ptr<Robot> robot = MakeRobot(config, &error);
  if (!robot) {
    args.PrintError(error);
    return 1;
  }
  std::fprintf(stderr, "testbed map: %s\n", robot->Description().c_str());
  for (const std::string& note : robot->Notes())
    std::fprintf(stderr, "testbed map: note: %s\n", note.c_str());

  // Progress every 5 s of wall time.
  auto last_report = std::chrono::steady_clock::now();
  options.progress = [&last_report](long read, int processed, double sensor_s) {
    const auto now = std::chrono::steady_clock::now();
    if (now - last_report < std::chrono::seconds(5)) return;
    last_report = now;
    std::fprintf(stderr, "testbed map: %.1f s of sensor time, %ld scans, %d updates\n", sensor_s,
                 read, processed);
  };
  hal::MappingResult result;
  const bool ok =
      hal::RunMapping(&robot->scans(), config.slam, options, StopRequested, &result, &error);
  const bool interrupted = StopRequested();
  if (!ok) std::fprintf(stderr, "testbed map: %s\n", error.c_str());
  if (result.scans_read == 0) {
    args.PrintError("no scan was mapped" + std::string(ok ? " (the stream was empty)" : ""));
    return 1;
  }

  std::string note;
  const Scores scores = Score(result, &note);
  if (!note.empty()) std::fprintf(stderr, "testbed map: %s\n", note.c_str());
  const double mean_ms = result.update_ms.empty() ? 0.0 : [&] {
    double sum = 0.0;
    for (double v : result.update_ms) sum += v;
    return sum / static_cast<double>(result.update_ms.size());
  }();
  const double p95_ms = Percentile(result.update_ms, 0.95);
  const double rtf = result.wall_seconds > 0 ? result.sensor_seconds / result.wall_seconds : 0.0;
  using hal::FormatDouble;
  std::string metrics = "{\n  \"robot\": " + JsonString(config.path) +
                        ",\n  \"backend\": " + JsonString(robot->Description()) +
                        ",\n  \"particles\": " + std::to_string(config.slam.particles) +
                        ",\n  \"threads\": " + std::to_string(options.threads) +
                        ",\n  \"seed\": " + std::to_string(seed) +
                        ",\n  \"scans_read\": " + std::to_string(result.scans_read) +
                        ",\n  \"scans_processed\": " + std::to_string(result.scans_processed) +
                        ",\n  \"images_skipped\": " + std::to_string(result.images_skipped) +
                        ",\n  \"sensor_seconds\": " + FormatDouble(result.sensor_seconds) +
                        ",\n  \"wall_seconds\": " + FormatDouble(result.wall_seconds) +
                        ",\n  \"real_time_factor\": " + FormatDouble(rtf) +
                        ",\n  \"update_ms_mean\": " + FormatDouble(mean_ms) +
                        ",\n  \"update_ms_p95\": " + FormatDouble(p95_ms) +
                        ",\n  \"peak_rss_mb\": " + FormatDouble(PeakResidentMegabytes()) +
                        ",\n  \"resamplings\": " + std::to_string(result.resamplings) +
                        ",\n  \"final_n_eff\": " + FormatDouble(result.final_n_eff) + ",\n  " +
                        UpdateReportsJson(result.updates) + ",\n  \"ended\": " +
                        JsonString(!ok              ? "error"
                                   : interrupted    ? "interrupted"
                                   : result.stopped ? "duration"
                                                    : "end of stream") +
                        ",\n  \"devices\": " + JsonString(robot->Summary());
  if (scores.known) {
    metrics += ",\n  \"ate_rmse_m\": " + FormatDouble(scores.slam.ate_rmse_m) +
               ",\n  \"ate_max_m\": " + FormatDouble(scores.slam.ate_max_m) +
               ",\n  \"ate_rot_rmse_deg\": " + FormatDouble(scores.slam.ate_rot_rmse_deg) +
               ",\n  \"odometry_ate_rmse_m\": " + FormatDouble(scores.odometry.ate_rmse_m) +
               ",\n  \"rel_trans_mean_m\": " + FormatDouble(scores.slam.rel_trans_mean_m) +
               ",\n  \"rel_rot_mean_deg\": " + FormatDouble(scores.slam.rel_rot_mean_deg);
  }
  metrics += "\n}\n";
  std::string write_error;
  if (!hal::WriteTrajectory(out + "/trajectory.txt", result.trajectory, &write_error) ||
      !hal::WriteTrajectory(out + "/odometry.txt", result.odometry, &write_error) ||
      (!result.ground_truth.empty() &&
       !hal::WriteTrajectory(out + "/groundtruth.txt", result.ground_truth, &write_error)) ||
      !hal::WriteGridMap(out + "/map.pgm", out + "/map.yaml", result.map, &write_error) ||
      !hal::WriteFileAtomically(out + "/updates.csv", UpdateReportsCsv(result.updates),
                                &write_error) ||
      !hal::WriteFileAtomically(out + "/metrics.json", metrics, &write_error)) {
    args.PrintError(write_error);
    return 1;
  }
  std::fprintf(stderr, "testbed map: %s\n", robot->Summary().c_str());
  std::fprintf(
      stderr,
      "testbed map: %d of %ld scans processed (%lld frames without image), %.1f s of sensor "
      "time in %.1f s (%.2fx real time), %.2f ms mean / %.2f ms p95 per update\n",
      result.scans_processed, result.scans_read, static_cast<long long>(result.images_skipped),
      result.sensor_seconds, result.wall_seconds, rtf, mean_ms, p95_ms);
  if (scores.known)
    std::fprintf(
        stderr,
        "testbed map: ATE RMSE %.3f m (max %.3f m) vs ground truth; odometry alone %.3f m\n",
        scores.slam.ate_rmse_m, scores.slam.ate_max_m, scores.odometry.ate_rmse_m);
  std::fprintf(
      stderr,
      "testbed map: wrote %s/{trajectory.txt,odometry.txt,%smap.pgm,map.yaml,metrics.json}\n",
      out.c_str(), result.ground_truth.empty() ? "" : "groundtruth.txt,");
  return ok ? 0 : 1;
}

}  // namespace testbed::cli
