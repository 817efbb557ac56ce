// `testbed kobuki-emulator`: a Kobuki base on a pseudo-terminal, fed by the simulation's wheels and
// gyro (or by an ideal kinematic model), so the real driver can be run against it (hardware in the
// loop). The protocol side is drivers/kobuki/kobuki_emulator.hpp; this file plugs the world in.
#include <pthread.h>
#include <signal.h>

#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <memory>
#include <string>
#include <vector>

#include "drivers/kobuki/kinematic_world.hpp"
#include "drivers/kobuki/kobuki_emulator.hpp"
#include "tools/testbed/args.hpp"
#include "tools/testbed/commands.hpp"
#ifdef TESTBED_HAVE_SIM
#include "sim/robot_profile.hpp"
#include "sim/sim_devices.hpp"
#endif

namespace testbed::cli {
namespace {

#ifdef TESTBED_HAVE_SIM
// The simulation as the emulator's world: the emulator's clock drives the simulation's; encoder
// ticks and gyro readings are the simulated sensors' latest samples (so their noise models and
// wheel slip reach the driver); commands become base velocity set-points.
class SimKobukiWorld : public drivers::KobukiWorld {
 public:
  explicit SimKobukiWorld(sim::SimRobot* robot)
      : robot_(robot), track_m_(robot->geometry().profile.track_width_m) {}

  bool AdvanceTo(std::int64_t time_ns, drivers::KobukiWorldState* state) override {
    if (!robot_->AdvanceTo(time_ns)) return false;
    encoders_.clear();
    gyro_.clear();
    if (robot_->base().ReadEncoders(time_ns, &encoders_) == hal::ReadStatus::kError ||
        robot_->gyro().Read(time_ns, &gyro_) == hal::ReadStatus::kError) {
      return false;
    }
    if (!encoders_.empty()) last_encoder_ = encoders_.back();
    for (const hal::GyroSample& g : gyro_) {
      // A gyro without its own heading: integrate the rate between samples.
      yaw_ = g.has_angle ? g.yaw_angle : yaw_ + g.yaw_rate * (g.stamp_ns - last_gyro_ns_) * 1e-9;
      yaw_rate_ = g.yaw_rate;
      last_gyro_ns_ = g.stamp_ns;
    }
    state->left_ticks = last_encoder_.left_ticks;
    state->right_ticks = last_encoder_.right_ticks;
    state->yaw_rad = yaw_;
    state->yaw_rate_rad_s = yaw_rate_;
    return true;
  }

  void Command(const drivers::kobuki::WheelSpeeds& wheels) override {
    const double v = 0.5 * (wheels.left_m_s + wheels.right_m_s);       // eq. (4) per second
    const double w = (wheels.right_m_s - wheels.left_m_s) / track_m_;  // eq. (3) per second
    robot_->base().SetVelocity(hal::VelocityCommand{v, w});
  }

 private:
  sim::SimRobot* robot_;
  double track_m_;
  std::vector<hal::WheelEncoderSample> encoders_;
  std::vector<hal::GyroSample> gyro_;
  hal::WheelEncoderSample last_encoder_;
  double yaw_ = 0.0, yaw_rate_ = 0.0;
  std::int64_t last_gyro_ns_ = 0;
};
#endif

// Blocks SIGINT/SIGTERM in every thread (call before any thread starts) so they can be waited for.
// Their disposition is reset first: a shell starts background jobs with SIGINT ignored, and an
// ignored signal is discarded even while blocked, so `kill -INT` would not stop the emulator.
sigset_t BlockStopSignals() {
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  return set;
}

// The world the emulator reports: the MuJoCo robot (which owns the simulation) or an ideal
// differential drive.
struct EmulatedWorld {
#ifdef TESTBED_HAVE_SIM
  std::unique_ptr<sim::SimRobot> robot;  // the simulation SimKobukiWorld reads
#endif
  std::unique_ptr<drivers::KobukiWorld> world;
};

// The --world the flags name, and the wheel base the emulator's base control uses; 0, or the exit
// code after printing why not.
int MakeWorld(const Args& args, unsigned long long seed, drivers::KobukiEmulatorOptions* options,
              EmulatedWorld* w) {
  const std::string world_name = args.Get("world");
  std::string error;
#ifdef TESTBED_HAVE_SIM
  if (world_name == "sim") {
    sim::SimRobotOptions sim_options;
    sim_options.scenario_file = args.Get("scenario");
    sim_options.scene_file = args.Get("scene");
    sim_options.profile_file = args.Get("profile");
    sim_options.seed = seed;
    sim_options.realtime = false;  // the emulator paces itself to the wall clock
    sim_options.camera.render = false;
    w->robot = sim::MakeSimRobot(sim_options, &error);
    if (!w->robot) {
      args.PrintError(error);
      return 1;
    }
    options->wheel_base_m = w->robot->geometry().profile.track_width_m;
    w->world = std::make_unique<SimKobukiWorld>(w->robot.get());
  }
#else
  (void)seed;
#endif
  if (world_name == "kinematic") {
    drivers::KinematicWorldOptions kinematic;
#ifdef TESTBED_HAVE_SIM
    sim::RobotProfile profile;
    if (!sim::LoadRobotProfile(args.Get("profile"), &profile, &error)) {
      args.PrintError(error);
      return 1;
    }
    kinematic.wheel_radius_m = profile.wheel_radius_m;
    kinematic.wheel_base_m = profile.track_width_m;
    kinematic.ticks_per_rev = profile.ticks_per_rev;
#endif
    options->wheel_base_m = kinematic.wheel_base_m;
    w->world = std::make_unique<drivers::KinematicWorld>(kinematic);
  }
  if (!w->world) {
    args.PrintError("--world expects sim or kinematic, got '" + world_name + "'");
    return 2;
  }
  return 0;
}

// Until the emulator's world ends, `duration_s` passed (0: no limit) or SIGINT/SIGTERM (true).
bool RunUntilStopped(const drivers::KobukiEmulator& emulator, const sigset_t& stop_signals,
                     double duration_s) {
  timespec started;
  clock_gettime(CLOCK_MONOTONIC, &started);
  while (emulator.running()) {
    const timespec tick = {0, 100000000};  // 100 ms
    const int sig = sigtimedwait(&stop_signals, nullptr, &tick);
    if (sig == SIGINT || sig == SIGTERM) return true;
    timespec now;
    clock_gettime(CLOCK_MONOTONIC, &now);
    const double elapsed = (now.tv_sec - started.tv_sec) + 1e-9 * (now.tv_nsec - started.tv_nsec);
    if (duration_s > 0 && elapsed >= duration_s) break;
  }
  return false;
}

}  // namespace

int RunKobukiEmulator(int argc, char** argv) {
  Args args(
      "kobuki-emulator",
      "testbed kobuki-emulator [--world sim|kinematic] [--scenario FILE] [--link PATH]",
      "Opens a pseudo-terminal and speaks the Kobuki serial protocol on it (50 Hz basic sensor\n"
      "and inertial data; base control commands), fed by the simulated robot's wheel encoders\n"
      "and gyro. Prints the terminal's path on stdout; point the Kobuki driver (robot file,\n"
      "port) at it or at --link. Runs until the scenario ends, --duration, or Ctrl-C.");
#ifdef TESTBED_HAVE_SIM
  args.AddOption("world", "sim (MuJoCo robot) or kinematic (ideal differential drive)", "sim");
#else
  args.AddOption("world", "kinematic (ideal differential drive; built without simulation)",
                 "kinematic");
#endif
  args.AddOption("scenario",
                 "scenario YAML (scene, route, people); the route drives the robot "
                 "until the first command arrives");
  args.AddOption("scene", "MJCF scene when no scenario is given", "scenes/empty.xml");
  args.AddOption("profile", "robot profile YAML (wheel radius, track, ticks per revolution)",
                 "models/profiles/kobuki.yaml");
  args.AddOption("seed", "seed of the simulated sensors' noise", "1");
  args.AddOption("link", "also create a symlink to the terminal at this path (e.g. /tmp/kobuki)");
  args.AddOption("duration", "seconds to run; 0: until the scenario ends or Ctrl-C", "0");
  if (!args.Parse(argc, argv)) return args.exit_code();
  double duration_s = 0;
  unsigned long long seed = 1;
  if (!args.GetDouble("duration", &duration_s) || !args.GetUint64("seed", &seed)) return 2;
  if (!(duration_s >= 0)) {
    args.PrintError("--duration expects seconds >= 0");
    return 2;
  }
  const std::string world_name = args.Get("world");
  drivers::KobukiEmulatorOptions options;
  options.link_path = args.Get("link");
  EmulatedWorld world;
  if (const int code = MakeWorld(args, seed, &options, &world); code != 0) return code;

  std::string error;
  const sigset_t stop_signals = BlockStopSignals();  // before the emulator's thread starts
  auto emulator = drivers::KobukiEmulator::Create(options, world.world.get(), &error);
  if (!emulator) {
    // The driver names itself ("kobuki-emulator: ..."); PrintError adds the command's own prefix.
    const std::string own = "kobuki-emulator: ";
    args.PrintError(error.compare(0, own.size(), own) == 0 ? error.substr(own.size()) : error);
    return 1;
  }
  std::printf("%s\n", emulator->slave_path().c_str());
  std::fflush(stdout);
  std::fprintf(
      stderr, "testbed kobuki-emulator: Kobuki protocol on %s%s (%s world), Ctrl-C stops\n",
      emulator->slave_path().c_str(),
      options.link_path.empty() ? "" : (" -> " + options.link_path).c_str(), world_name.c_str());
  emulator->Start();
  const bool interrupted = RunUntilStopped(*emulator, stop_signals, duration_s);
  emulator->Stop();
  const drivers::KobukiEmulatorStats s = emulator->stats();
  std::fprintf(stderr,
               "testbed kobuki-emulator: %s; %llu packets sent, %llu not read, %llu commands "
               "received\n",
               interrupted ? "interrupted" : (emulator->error().empty() ? "done" : "world ended"),
               static_cast<unsigned long long>(s.packets_sent),
               static_cast<unsigned long long>(s.packets_unread),
               static_cast<unsigned long long>(s.commands));
  return 0;
}

}  // namespace testbed::cli
