#include "tools/testbed/sim_kobuki_loop.hpp"

#include <algorithm>
#include <chrono>
#include <mutex>
#include <vector>

#include "drivers/kobuki/kobuki_emulator.hpp"

namespace testbed::cli {
namespace {

using SteadyClock = std::chrono::steady_clock;

// The simulated time as the driver's robot clock: the simulation time published after each camera
// read plus the wall time since, capped at 50 ms ahead (when the simulation runs slower than real
// time) and never going back.
class FollowingClock : public hal::Clock {
 public:
  void Publish(std::int64_t sim_ns) {
    std::lock_guard<std::mutex> lock(mutex_);
    sim_ns_ = sim_ns;
    at_ = SteadyClock::now();
  }
  std::int64_t NowNs() const override {
    std::lock_guard<std::mutex> lock(mutex_);
    const std::int64_t elapsed =
        std::chrono::duration_cast<std::chrono::nanoseconds>(SteadyClock::now() - at_).count();
    last_ = std::max(last_, sim_ns_ + std::min<std::int64_t>(elapsed, 50000000));
    return last_;
  }

 private:
  mutable std::mutex mutex_;
  std::int64_t sim_ns_ = 0;
  mutable std::int64_t last_ = 0;
  SteadyClock::time_point at_ = SteadyClock::now();
};

// What the emulator's thread and the mapping thread exchange: the simulated sensors' latest
// readings (out) and the last base command (in). The simulation itself is touched by the mapping
// thread only.
struct Shared {
  sim::SimRobot* robot = nullptr;
  double track_m = 0.0;
  FollowingClock clock;
  std::mutex mutex;  // guards the members below
  drivers::KobukiWorldState state;
  bool has_command = false;
  hal::VelocityCommand command;
};

// The simulated camera; every read also moves the simulated wheels' and gyro's latest readings to
// the emulator and the emulator's last command to the simulation.
class FeedingCamera : public hal::DepthCamera {
 public:
  explicit FeedingCamera(Shared* s) : s_(s) {}
  hal::CameraIntrinsics Intrinsics() const override { return s_->robot->camera().Intrinsics(); }
  hal::ReadStatus Read(hal::DepthFrame* depth, hal::ColorFrame* color) override {
    {
      std::lock_guard<std::mutex> lock(s_->mutex);
      if (s_->has_command) s_->robot->base().SetVelocity(s_->command);
      s_->has_command = false;
    }
    const hal::ReadStatus status = s_->robot->camera().Read(depth, color);
    const std::int64_t now = s_->robot->clock().NowNs();
    encoders_.clear();
    gyro_.clear();
    s_->robot->base().ReadEncoders(now, &encoders_);
    s_->robot->gyro().Read(now, &gyro_);
    {
      std::lock_guard<std::mutex> lock(s_->mutex);
      drivers::KobukiWorldState& st = s_->state;
      if (!encoders_.empty()) {
        st.left_ticks = encoders_.back().left_ticks;
        st.right_ticks = encoders_.back().right_ticks;
      }
      for (const hal::GyroSample& g : gyro_) {
        // A gyro without its own heading: integrate the rate between samples.
        st.yaw_rad = g.has_angle ? g.yaw_angle
                                 : st.yaw_rad + g.yaw_rate * (g.stamp_ns - last_gyro_ns_) * 1e-9;
        st.yaw_rate_rad_s = g.yaw_rate;
        last_gyro_ns_ = g.stamp_ns;
      }
    }
    s_->clock.Publish(now);
    return status;
  }
  // Two phases as the simulated camera reads them: Read only drains the simulated wheels and gyro
  // (the simulation stays at the frame's instant), so the frame's images can still be rendered.
  std::int64_t LastStampNs() const override { return s_->robot->camera().LastStampNs(); }
  bool CanRetrieve() const override { return s_->robot->camera().CanRetrieve(); }
  hal::ReadStatus Retrieve(hal::DepthFrame* depth, hal::ColorFrame* color) override {
    return s_->robot->camera().Retrieve(depth, color);
  }
  std::string LastError() const override { return s_->robot->camera().LastError(); }

 private:
  Shared* s_;
  std::vector<hal::WheelEncoderSample> encoders_;
  std::vector<hal::GyroSample> gyro_;
  std::int64_t last_gyro_ns_ = 0;
};

// The emulator's world: the latest readings the camera reads moved over; commands become velocity
// set-points applied at the next camera read. Never waits for the simulation.
class SimWorld : public drivers::KobukiWorld {
 public:
  explicit SimWorld(Shared* s) : s_(s) {}
  bool AdvanceTo(std::int64_t, drivers::KobukiWorldState* state) override {
    std::lock_guard<std::mutex> lock(s_->mutex);
    *state = s_->state;
    return true;
  }
  void Command(const drivers::kobuki::WheelSpeeds& wheels) override {
    std::lock_guard<std::mutex> lock(s_->mutex);
    s_->command.linear = 0.5 * (wheels.left_m_s + wheels.right_m_s);           // eq. (4)
    s_->command.angular = (wheels.right_m_s - wheels.left_m_s) / s_->track_m;  // eq. (3)
    s_->has_command = true;
  }

 private:
  Shared* s_;
};

}  // namespace

// Declared in destruction order reversed: the driver goes first, then the emulator (its thread
// reads the world), then the world and the shared simulation state.
struct SimKobukiLoop::Parts {
  Shared shared;
  std::unique_ptr<SimWorld> world;
  std::unique_ptr<drivers::KobukiEmulator> emulator;
  std::unique_ptr<FeedingCamera> camera;
  std::unique_ptr<drivers::KobukiBase> base;
  std::unique_ptr<hal::Gyro> gyro;
};

std::unique_ptr<SimKobukiLoop> SimKobukiLoop::Start(sim::SimRobot* robot,
                                                    const drivers::KobukiOptions& options,
                                                    std::string* error) {
  auto p = std::make_unique<Parts>();
  p->shared.robot = robot;
  p->shared.clock.Publish(robot->clock().NowNs());
  const double track = robot->geometry().profile.track_width_m;
  p->shared.track_m = track;
  p->world = std::make_unique<SimWorld>(&p->shared);
  drivers::KobukiEmulatorOptions emulator_options;
  emulator_options.wheel_base_m = track;
  p->emulator = drivers::KobukiEmulator::Create(emulator_options, p->world.get(), error);
  if (!p->emulator) return nullptr;
  p->emulator->Start();
  drivers::KobukiOptions driver = options;
  driver.port = p->emulator->slave_path();
  driver.wheel_base_m = track;
  p->base = drivers::MakeKobukiBase(driver, &p->shared.clock, error);
  if (!p->base) {
    *error = "Kobuki driver on the emulator's " + driver.port + ": " + *error;
    return nullptr;
  }
  p->gyro = p->base->MakeGyro();
  p->camera = std::make_unique<FeedingCamera>(&p->shared);
  return std::unique_ptr<SimKobukiLoop>(new SimKobukiLoop(std::move(p)));
}

SimKobukiLoop::SimKobukiLoop(std::unique_ptr<Parts> parts) : parts_(std::move(parts)) {}
SimKobukiLoop::~SimKobukiLoop() = default;

hal::DepthCamera& SimKobukiLoop::camera() { return *parts_->camera; }
hal::Base& SimKobukiLoop::base() { return *parts_->base; }
hal::Gyro& SimKobukiLoop::gyro() { return *parts_->gyro; }
drivers::KobukiStats SimKobukiLoop::driver_stats() const { return parts_->base->Stats(); }
const std::string& SimKobukiLoop::pty_path() const { return parts_->emulator->slave_path(); }

}  // namespace testbed::cli
