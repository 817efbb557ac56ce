// A Kobuki base emulator on a pseudo-terminal: it speaks the robot's side of the serial protocol
// (50 Hz feedback with basic sensor data and inertial data; base control commands in), so the real
// driver, unchanged, can be tested against it (hardware in the loop). What it reports and what the
// commands drive is a KobukiWorld: the simulation in `testbed kobuki-emulator`, a kinematic model
// in the tests. The emulator itself has no simulation dependency.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "drivers/kobuki/kobuki_codec.hpp"

namespace testbed::drivers {

/// The emulated robot's state, as its firmware would report it.
struct KobukiWorldState {
  std::uint16_t left_ticks = 0;   ///< left wheel encoder counter (wraps at 65536)
  std::uint16_t right_ticks = 0;  ///< right wheel encoder counter (wraps at 65536)
  double yaw_rad = 0.0;           ///< gyro heading, rad, counter-clockwise, any range
  double yaw_rate_rad_s = 0.0;    ///< gyro yaw rate, rad/s, counter-clockwise
};

/// What the emulator reads from and drives. Called from the emulator's thread only.
class KobukiWorld {
 public:
  virtual ~KobukiWorld() = default;
  /// Advances the world to `time_ns` (ns since the emulator started; called every period) and fills
  /// `state`. Returns false when the world has ended (the emulator then stops).
  virtual bool AdvanceTo(std::int64_t time_ns, KobukiWorldState* state) = 0;
  /// A base control command arrived, as the wheel speeds the firmware would run (m/s).
  virtual void Command(const kobuki::WheelSpeeds& wheels) = 0;
};

struct KobukiEmulatorOptions {
  std::string link_path;        ///< if set: a symlink to the pty's slave (replaced atomically)
  int period_ms = 20;           ///< ms between feedback packets (Kobuki: 50 Hz)
  double wheel_base_m = 0.230;  ///< m, to decode base control radius commands
  std::uint8_t battery = 165;   ///< battery voltage reported, 0.1 V
  int corrupt_every_n = 0;      ///< > 0: every n-th packet has a payload byte flipped (tests)
  int garbage_every_n = 0;      ///< > 0: every n-th packet is preceded by 5 garbage bytes (tests)
  /// false: valid packets carrying only an unknown sub-payload, no sensor data (tests)
  bool sensor_data = true;
  /// > 0: the n-th packet reports both encoders 30000 ticks ahead, once (a corrupt packet whose
  /// checksum still matches; tests)
  int encoder_jump_at = 0;
  /// Running late (busy machine, world lock held): true skips the missed periods, so a packet's
  /// timestamp is its sampling time (a firmware's clock never waits); false sends them back to back
  /// with the world advanced period by period (exactly reproducible world times, for tests).
  bool skip_late_ticks = true;
};

struct KobukiEmulatorStats {
  std::uint64_t packets_sent = 0;       ///< feedback packets written (corrupted ones included)
  std::uint64_t packets_corrupted = 0;  ///< of those, with a flipped byte
  std::uint64_t garbage_bytes = 0;      ///< garbage bytes written
  std::uint64_t packets_unread = 0;     ///< not written: nobody is reading the slave (buffer full)
  std::uint64_t commands = 0;           ///< base control commands received
  std::uint64_t bad_command_bytes = 0;  ///< command bytes discarded (garbage, bad checksums)
  std::uint64_t late_ticks = 0;         ///< periods skipped because the emulator ran late
};

class KobukiEmulator {
 public:
  /// Opens the pseudo-terminal (raw, 115200 8N1) and the optional symlink. `world` must outlive the
  /// emulator. Null with `*error` on failure.
  static std::unique_ptr<KobukiEmulator> Create(const KobukiEmulatorOptions& options,
                                                KobukiWorld* world, std::string* error);
  ~KobukiEmulator();  ///< stops, closes the pty, removes the symlink
  KobukiEmulator(const KobukiEmulator&) = delete;
  KobukiEmulator& operator=(const KobukiEmulator&) = delete;

  /// The path a driver opens (e.g. /dev/pts/7).
  const std::string& slave_path() const { return slave_path_; }
  /// Starts the emulator's thread: time 0 is now; a packet every period_ms, paced to the wall
  /// clock.
  void Start();
  /// Stops the thread (idempotent).
  void Stop();
  /// False once stopped, the world ended or the pty failed.
  bool running() const { return running_; }
  /// While paused the world keeps running but no feedback is sent (a stalled base). Synchronous:
  /// when SetPaused(true) returns, no packet is being written and none will be until resumed.
  void SetPaused(bool paused);
  /// Simulates unplugging the cable: closes the pty (the driver sees a hang-up). Waits until done.
  void Unplug();
  KobukiEmulatorStats stats() const;
  /// Why the emulator stopped on its own (empty if it did not).
  std::string error() const;

 private:
  KobukiEmulator(const KobukiEmulatorOptions& options, KobukiWorld* world);
  void Run();
  void Tick(std::int64_t time_ns);
  void ReadCommands();
  void SendFeedback(std::int64_t time_ns, const KobukiWorldState& state);
  void ClosePty();

  const KobukiEmulatorOptions options_;
  KobukiWorld* const world_;
  int master_fd_ = -1;
  int slave_keeper_fd_ = -1;  // keeps the slave configured and open between driver sessions
  std::string slave_path_;
  bool own_link_ = false;

  kobuki::PacketDecoder commands_{kobuki::Direction::kCommand};
  std::uint64_t packet_count_ = 0;

  mutable std::mutex mutex_;  // guards stats_, error_, stop_requested_, unplug_*, pause*
  std::condition_variable wake_;
  KobukiEmulatorStats stats_;
  std::string error_;
  bool stop_requested_ = false;
  bool unplug_requested_ = false;
  bool unplugged_ = false;
  std::atomic<bool> running_{false};
  bool pause_requested_ = false;  // guarded by mutex_
  bool paused_ = false;           // what the emulator's thread last acted on; guarded by mutex_
  std::thread thread_;
};

}  // namespace testbed::drivers
