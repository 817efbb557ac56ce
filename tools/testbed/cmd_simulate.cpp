// `testbed simulate`: runs a scenario in the simulation headless (or paced to real time) and writes
// what happened: the ground-truth trajectory at every sensor stamp, the raw encoder and gyro
// streams, the wheel-only odometry, per-frame depth statistics and a summary. Every file is written
// atomically.
#include <chrono>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <sstream>

#include "hal/atomic_file.hpp"
#include "hal/robot_config.hpp"
#include "hal/sim_section.hpp"
#include "hal/trajectory_io.hpp"
#include "sim/error_presets.hpp"
#include "sim/sim_config.hpp"
#include "sim/sim_devices.hpp"
#include "sim/simulation.hpp"
#include "sim/wheel_odometry.hpp"
#include "tools/testbed/args.hpp"
#include "tools/testbed/commands.hpp"

namespace testbed::cli {
namespace {

bool Write(const Args& args, const std::string& path, const std::string& text) {
  std::string error;
  if (!hal::WriteFileAtomically(path, text, &error)) {
    args.PrintError(error);
    return false;
  }
  return true;
}

double Seconds(std::int64_t ns) { return static_cast<double>(ns) * 1e-9; }

// Reads every depth frame to the end of the scenario: frames.txt's text (the fraction of pixels
// with a return per frame) and the sum of those fractions; a progress line every 10 s simulated.
bool ReadAllFrames(sim::SimRobot* robot, std::string* frames_text, double* valid_sum,
                   std::string* error) {
  std::ostringstream frames;
  frames << "# stamp_ns valid_fraction (depth pixels with a return)\n";
  hal::DepthFrame depth;
  hal::ReadStatus status;
  std::int64_t next_report_ns = 10'000'000'000;
  while ((status = robot->camera().Read(&depth, nullptr)) == hal::ReadStatus::kOk) {
    std::size_t valid = 0;
    for (float z : depth.depth_m) valid += z > 0.0f;
    const double fraction =
        depth.depth_m.empty() ? 0.0 : static_cast<double>(valid) / depth.depth_m.size();
    *valid_sum += fraction;
    frames << depth.stamp_ns << ' ' << fraction << '\n';
    if (depth.stamp_ns >= next_report_ns) {
      next_report_ns += 10'000'000'000;
      const slam::Pose2 p = robot->TruePose();
      std::fprintf(stderr, "testbed simulate: t = %.0f s, pose (%.2f, %.2f, %.2f)\n",
                   Seconds(depth.stamp_ns), p.x, p.y, p.theta);
    }
  }
  if (status == hal::ReadStatus::kError) {
    *error = robot->camera().LastError();
    return false;
  }
  *frames_text = frames.str();
  return true;
}

// The simulation's options from the flags and the robot file: 0, or the exit code of an error
// (printed).
int ReadSimulateOptions(const Args& args, sim::SimRobotOptions* out, unsigned long long* seed_out) {
  unsigned long long seed = 0;
  int band_rows = 0;
  if (!args.GetUint64("seed", &seed) || !args.GetInt("band-rows", &band_rows)) return 2;

  sim::SimRobotOptions& options = *out;
  std::string error;
  if (args.Has("robot")) {
    // The one strict reader of robot files (duplicate and unknown keys, file and line).
    hal::RobotConfig config;
    if (!hal::LoadRobotConfig(args.Get("robot"), {}, &config, &error)) {
      args.PrintError(error);
      return 1;
    }
    if (!config.has_sim) {
      args.PrintError(config.path + ": no `sim` section (not a simulated robot)");
      return 1;
    }
    if (!sim::ParseSimRobotOptions(config.sim->node, config.path, config.sim_base_dir, &options,
                                   &error)) {
      args.PrintError(error);
      return 1;
    }
    if (!args.Has("seed")) seed = options.seed;
  }
  if (args.Has("errors") || !args.Has("robot")) {
    sim::ErrorPreset preset = sim::ErrorPreset::kRealistic;
    if (args.Has("errors") && !sim::ParseErrorPreset(args.Get("errors"), &preset)) {
      args.PrintError("--errors must be ideal, realistic or harsh");
      return 2;
    }
    sim::ApplyErrorPreset(preset, &options);
  }
  if (args.Has("scenario")) options.scenario_file = args.Get("scenario");
  if (options.scenario_file.empty()) {
    args.PrintError("needs --scenario (or a --robot file naming one)");
    return 2;
  }
  if (args.Has("profile")) options.profile_file = args.Get("profile");
  options.seed = seed;
  options.realtime = args.Flag("realtime");
  options.camera.render = !args.Flag("no-render");
  options.camera.band_rows = band_rows;
  const std::string resolution = args.Get("resolution");
  if (resolution == "320x240") {
    options.camera.width = 320;
    options.camera.height = 240;
  } else if (resolution != "640x480") {
    args.PrintError("--resolution expects 640x480 or 320x240, got '" + resolution + "'");
    return 2;
  }
  *seed_out = seed;
  return 0;
}

std::string EncoderText(const std::vector<hal::WheelEncoderSample>& encoders) {
  std::ostringstream text;
  text << "# stamp_ns left_ticks right_ticks (16-bit counters)\n";
  for (const auto& e : encoders)
    text << e.stamp_ns << ' ' << e.left_ticks << ' ' << e.right_ticks << '\n';
  return text.str();
}

std::string GyroText(const std::vector<hal::GyroSample>& gyro) {
  std::ostringstream text;
  text.precision(17);
  text << "# stamp_ns yaw_rate (rad/s) yaw_angle (rad)\n";
  for (const auto& g : gyro) text << g.stamp_ns << ' ' << g.yaw_rate << ' ' << g.yaw_angle << '\n';
  return text.str();
}

// What the run measured besides the robot's own state.
struct RunFigures {
  double simulated_s, wall_s, cpu_s;
  double valid_sum;  // sum over frames of the fraction of depth pixels with a return
  std::size_t encoder_samples, gyro_samples;
};

// summary.txt: the scenario, the profile, speed, the sensors' counts, the route and the
// wheel-only odometry's end error.
std::string SummaryText(sim::SimRobot& robot, const std::string& scenario, unsigned long long seed,
                        const slam::Pose2& start, const std::vector<slam::StampedPose>& odometry,
                        const RunFigures& f) {
  const sim::RobotProfile& profile = robot.geometry().profile;
  const auto& truth = robot.GroundTruth();
  double path_length = 0.0;
  for (std::size_t i = 1; i < truth.size(); ++i) {
    path_length +=
        std::hypot(truth[i].pose.x - truth[i - 1].pose.x, truth[i].pose.y - truth[i - 1].pose.y);
  }
  const slam::Pose2 end = robot.TruePose();
  const slam::Pose2 odo_end = odometry.empty() ? start : odometry.back().pose;
  const sim::SimRobot::Stats st = robot.stats();
  char summary[2048];
  std::snprintf(
      summary, sizeof summary,
      "scenario: %s\nseed: %llu\nprofile: %s (wheel radius %.4f m, track %.4f m, %.2f ticks/rev)\n"
      "simulated_s: %.3f\nwall_s: %.3f\ncpu_s: %.3f\nrealtime_factor: %.2f\nphysics_steps: %" PRId64
      "\n"
      "depth_frames: %" PRId64 "\nframes_dropped_by_faults: %" PRId64
      "\nmean_valid_depth_fraction: %.4f\n"
      "encoder_samples: %zu\ngyro_samples: %zu\nground_truth_poses: %zu\nwaypoints_reached: %d\n"
      "route_done: %s\npath_length_m: %.3f\nstart_pose: %.4f %.4f %.4f\nend_pose: %.4f %.4f %.4f\n"
      "odometry_end_pose: %.4f %.4f %.4f\nodometry_end_error_m: "
      "%.4f\nodometry_end_heading_error_rad: %.4f\n"
      "mujoco_warnings: %d\n",
      scenario.c_str(), seed, profile.name.c_str(), profile.wheel_radius_m, profile.track_width_m,
      profile.ticks_per_rev, f.simulated_s, f.wall_s, f.cpu_s,
      f.wall_s > 0 ? f.simulated_s / f.wall_s : 0.0, st.physics_steps, st.frames, st.frames_dropped,
      st.frames > 0 ? f.valid_sum / st.frames : 0.0, f.encoder_samples, f.gyro_samples,
      truth.size(), st.waypoints_reached, st.route_done ? "true" : "false", path_length, start.x,
      start.y, start.theta, end.x, end.y, end.theta, odo_end.x, odo_end.y, odo_end.theta,
      std::hypot(odo_end.x - end.x, odo_end.y - end.y),
      slam::NormalizeAngle(odo_end.theta - end.theta), robot.simulation().WarningCount());
  return summary;
}

// The flags of `testbed simulate` (read by ReadSimulateOptions).
void AddSimulateOptions(Args* a) {
  a->AddOption("scenario",
               "scenario YAML, e.g. scenarios/restaurant_loop.yaml (overrides --robot's)");
  a->AddOption("robot",
               "robot file whose `sim` section (sensor errors, camera, profile, scenario) to use, "
               "e.g. robots/sim-restaurant.yaml");
  a->AddOption("out", "output folder (created if missing)", "", true);
  a->AddOption("seed", "seed of every random draw (same seed: bit-identical output)", "1");
  a->AddOption("resolution", "depth/color resolution: 640x480 or 320x240", "640x480");
  a->AddOption("errors",
               "sensor errors: ideal, realistic or harsh (sim/error_presets.hpp); default: the "
               "robot file's, else realistic",
               "");
  a->AddOption("profile", "robot profile YAML overriding the scenario's (models/profiles/*.yaml)");
  a->AddOption("band-rows", "render only this many depth rows around the optical centre (0: full)",
               "0");
  a->AddFlag("realtime", "pace the simulation to the wall clock");
  a->AddFlag("no-render", "do not render the camera (frames carry stamps only)");
}

}  // namespace

int RunSimulate(int argc, char** argv) {
  Args args(
      "simulate",
      "testbed simulate --scenario FILE --out DIR [--seed S] [--realtime] [--no-render] "
      "[--resolution 640x480|320x240] [--band-rows N]",
      "Runs a scenario (scenarios/*.yaml: scene, route, people, moved bodies, sensor faults) in\n"
      "the MuJoCo simulation and writes to DIR: groundtruth.txt (true base pose at every sensor\n"
      "stamp, `t x y theta`), odometry.txt (wheel-only dead reckoning from the encoders, started\n"
      "at the true start pose), encoders.txt (`stamp_ns left right`, 16-bit ticks), gyro.txt\n"
      "(`stamp_ns yaw_rate yaw_angle`), frames.txt (`stamp_ns valid_fraction` per depth frame)\n"
      "and summary.txt. The depth camera is rendered off-screen with its noise unless\n"
      "--no-render (physics and proprioceptive sensors only, much faster).");
  AddSimulateOptions(&args);
  if (!args.Parse(argc, argv)) return args.exit_code();
  sim::SimRobotOptions options;
  unsigned long long seed = 0;
  if (const int code = ReadSimulateOptions(args, &options, &seed); code != 0) return code;
  std::string error;
  const std::string out = args.Get("out");
  if (!hal::MakeDirectories(out, &error)) {
    args.PrintError(error);
    return 1;
  }
  const auto wall_start = std::chrono::steady_clock::now();
  const std::clock_t cpu_start = std::clock();
  std::unique_ptr<sim::SimRobot> robot = sim::MakeSimRobot(options, &error);
  if (!robot) {
    args.PrintError(error);
    return 1;
  }
  const slam::Pose2 start = robot->TruePose();

  std::string frames;
  double valid_sum = 0.0;
  if (!ReadAllFrames(robot.get(), &frames, &valid_sum, &error)) {
    args.PrintError(error);
    return 1;
  }
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  const double cpu_s = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;

  const std::int64_t now = robot->clock().NowNs();
  std::vector<hal::WheelEncoderSample> encoders;
  std::vector<hal::GyroSample> gyro;
  robot->base().ReadEncoders(now, &encoders);
  robot->gyro().Read(now, &gyro);
  const std::string enc_text = EncoderText(encoders), gyro_text = GyroText(gyro);
  const sim::RobotProfile& profile = robot->geometry().profile;
  const std::vector<slam::StampedPose> odometry =
      sim::IntegrateWheelOdometry(encoders, profile, start);

  const auto& truth = robot->GroundTruth();
  const RunFigures figures{Seconds(now), wall_s, cpu_s, valid_sum, encoders.size(), gyro.size()};
  const std::string summary =
      SummaryText(*robot, options.scenario_file, seed, start, odometry, figures);

  if (!hal::WriteTrajectory(out + "/groundtruth.txt", truth, &error) ||
      !hal::WriteTrajectory(out + "/odometry.txt", odometry, &error)) {
    args.PrintError(error);
    return 1;
  }
  if (!Write(args, out + "/encoders.txt", enc_text) || !Write(args, out + "/gyro.txt", gyro_text) ||
      !Write(args, out + "/frames.txt", frames) || !Write(args, out + "/summary.txt", summary)) {
    return 1;
  }
  std::fputs(summary.c_str(), stdout);
  std::printf("wrote %s/{groundtruth,odometry,encoders,gyro,frames,summary}.txt\n", out.c_str());
  return 0;
}

}  // namespace testbed::cli
