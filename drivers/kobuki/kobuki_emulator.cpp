#include "drivers/kobuki/kobuki_emulator.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>

#include "drivers/kobuki/serial_port.hpp"

namespace testbed::drivers {
namespace {

// A sub-payload id the Kobuki protocol does not define (decoders skip it by its length).
kobuki::SubPayload UnknownSubPayload() { return {0x7E, {0x01, 0x02, 0x03}}; }

constexpr double kRadToCentideg = 18000.0 / M_PI;

std::int16_t ToCentideg(double rad) {
  double c = std::round(rad * kRadToCentideg);
  if (c > 32767) c = 32767;
  if (c < -32768) c = -32768;
  return static_cast<std::int16_t>(c);
}

// Points `link` at `target`: a new symlink renamed over the old one, so readers never see a gap.
// Refuses to replace anything but a symlink.
bool PlaceSymlink(const std::string& target, const std::string& link, std::string* error) {
  struct stat st;
  if (::lstat(link.c_str(), &st) == 0 && !S_ISLNK(st.st_mode)) {
    *error = "kobuki-emulator: " + link + " exists and is not a symlink; not replacing it";
    return false;
  }
  const std::string tmp = link + ".tmp" + std::to_string(::getpid());
  ::unlink(tmp.c_str());
  if (::symlink(target.c_str(), tmp.c_str()) != 0 || ::rename(tmp.c_str(), link.c_str()) != 0) {
    *error = "kobuki-emulator: cannot create symlink " + link + ": " + std::strerror(errno);
    ::unlink(tmp.c_str());
    return false;
  }
  return true;
}

}  // namespace

std::unique_ptr<KobukiEmulator> KobukiEmulator::Create(const KobukiEmulatorOptions& options,
                                                       KobukiWorld* world, std::string* error) {
  if (options.period_ms <= 0 || options.wheel_base_m <= 0 || options.corrupt_every_n < 0 ||
      options.garbage_every_n < 0) {
    *error = "kobuki-emulator: period_ms and wheel_base_m must be > 0, fault periods >= 0";
    return nullptr;
  }
  std::unique_ptr<KobukiEmulator> emulator(new KobukiEmulator(options, world));
  const int master = ::posix_openpt(O_RDWR | O_NOCTTY);
  if (master < 0) {
    *error = std::string("kobuki-emulator: posix_openpt failed: ") + std::strerror(errno);
    return nullptr;
  }
  emulator->master_fd_ = master;
  char name[256];
  if (::grantpt(master) != 0 || ::unlockpt(master) != 0 ||
      ::ptsname_r(master, name, sizeof name) != 0) {
    *error =
        std::string("kobuki-emulator: cannot set up the pseudo-terminal: ") + std::strerror(errno);
    return nullptr;
  }
  emulator->slave_path_ = name;
  ::fcntl(master, F_SETFL, ::fcntl(master, F_GETFL) | O_NONBLOCK);
  ::fcntl(master, F_SETFD, FD_CLOEXEC);
  // Keep one slave descriptor open: the raw settings stick, and the master does not see a hang-up
  // each time a driver closes its end.
  emulator->slave_keeper_fd_ = ::open(name, O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (emulator->slave_keeper_fd_ < 0) {
    *error = "kobuki-emulator: cannot open " + emulator->slave_path_ + ": " + std::strerror(errno);
    return nullptr;
  }
  if (!ConfigureRawTerminal(emulator->slave_keeper_fd_, 115200, emulator->slave_path_, error)) {
    return nullptr;
  }
  if (!options.link_path.empty()) {
    if (!PlaceSymlink(emulator->slave_path_, options.link_path, error)) return nullptr;
    emulator->own_link_ = true;
  }
  return emulator;
}

KobukiEmulator::KobukiEmulator(const KobukiEmulatorOptions& options, KobukiWorld* world)
    : options_(options), world_(world) {}

KobukiEmulator::~KobukiEmulator() {
  Stop();
  ClosePty();
  if (own_link_) {
    char target[256];
    const ssize_t n = ::readlink(options_.link_path.c_str(), target, sizeof target - 1);
    if (n > 0 && std::string(target, static_cast<std::size_t>(n)) == slave_path_) {
      ::unlink(options_.link_path.c_str());  // only if it is still ours
    }
  }
}

void KobukiEmulator::ClosePty() {
  if (master_fd_ >= 0) ::close(master_fd_);
  if (slave_keeper_fd_ >= 0) ::close(slave_keeper_fd_);
  master_fd_ = slave_keeper_fd_ = -1;
}

void KobukiEmulator::Start() {
  if (thread_.joinable()) return;
  running_ = true;
  thread_ = std::thread([this] { Run(); });
}

void KobukiEmulator::Stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_requested_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
  std::lock_guard<std::mutex> lock(mutex_);
  running_ = false;
}

void KobukiEmulator::Unplug() {
  std::unique_lock<std::mutex> lock(mutex_);
  if (!thread_.joinable() || !running_) {
    lock.unlock();
    ClosePty();
    return;
  }
  unplug_requested_ = true;
  wake_.notify_all();
  wake_.wait(lock, [this] { return unplugged_ || !running_; });
}

void KobukiEmulator::SetPaused(bool paused) {
  std::unique_lock<std::mutex> lock(mutex_);
  pause_requested_ = paused;
  if (!running_) {
    paused_ = paused;
    return;
  }
  wake_.notify_all();
  wake_.wait(lock, [this] { return paused_ == pause_requested_ || !running_; });
}

KobukiEmulatorStats KobukiEmulator::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stats_;
}

std::string KobukiEmulator::error() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return error_;
}

void KobukiEmulator::Run() {
  const auto start = std::chrono::steady_clock::now();
  const auto period = std::chrono::milliseconds(options_.period_ms);
  bool paused = false;
  for (std::int64_t k = 0;; ++k) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      const auto deadline = start + k * period;
      for (;;) {  // until the tick is due; requests are served while waiting
        wake_.wait_until(lock, deadline, [this] {
          return stop_requested_ || (unplug_requested_ && !unplugged_) ||
                 paused_ != pause_requested_;
        });
        if (stop_requested_) break;
        if (unplug_requested_ && !unplugged_) {
          ClosePty();
          unplugged_ = true;
        }
        if (paused_ != pause_requested_) paused_ = pause_requested_;  // no write is in flight
        wake_.notify_all();
        if (std::chrono::steady_clock::now() >= deadline) break;
      }
      if (stop_requested_) break;
      paused = paused_;
      // Late (the world's lock was held, the machine is busy): skip the missed ticks, as a firmware
      // whose clock never waits would, so a packet's timestamp is always when it was sampled.
      const std::int64_t due = (std::chrono::steady_clock::now() - start) / period;
      if (due > k && options_.skip_late_ticks) {
        stats_.late_ticks += static_cast<std::uint64_t>(due - k);
        k = due;
      }
    }
    const std::int64_t time_ns = k * static_cast<std::int64_t>(options_.period_ms) * 1000000;
    if (master_fd_ >= 0) ReadCommands();
    KobukiWorldState state;
    if (!world_->AdvanceTo(time_ns, &state)) {
      std::lock_guard<std::mutex> lock(mutex_);
      error_ = "kobuki-emulator: the world ended";
      break;
    }
    if (master_fd_ >= 0 && !paused) SendFeedback(time_ns, state);
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);  // waiters check running_ under the lock
    running_ = false;
  }
  wake_.notify_all();
}

void KobukiEmulator::ReadCommands() {
  std::uint8_t buffer[256];
  std::vector<kobuki::Packet> packets;
  for (;;) {
    const ssize_t n = ::read(master_fd_, buffer, sizeof buffer);
    if (n <= 0) break;  // EAGAIN: nothing more; EIO: no driver has the slave open (harmless)
    commands_.Feed(buffer, static_cast<std::size_t>(n), &packets);
  }
  std::uint64_t commands = 0;
  for (const kobuki::Packet& p : packets) {
    if (!p.base_control) continue;
    world_->Command(kobuki::WheelSpeedsFromBaseControl(*p.base_control, options_.wheel_base_m));
    ++commands;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  stats_.commands += commands;
  const kobuki::DecoderStats& d = commands_.stats();
  stats_.bad_command_bytes = d.discarded_bytes;
}

void KobukiEmulator::SendFeedback(std::int64_t time_ns, const KobukiWorldState& state) {
  kobuki::BasicSensorData basic;
  basic.timestamp_ms = static_cast<std::uint16_t>((time_ns / 1000000) & 0xFFFF);
  basic.left_encoder = state.left_ticks;
  basic.right_encoder = state.right_ticks;
  basic.battery = options_.battery;
  kobuki::InertialSensorData inertial;
  inertial.angle_centideg = ToCentideg(std::remainder(state.yaw_rad, 2.0 * M_PI));  // +-180 deg
  inertial.angle_rate_centideg_s = ToCentideg(state.yaw_rate_rad_s);
  ++packet_count_;
  if (options_.encoder_jump_at > 0 &&
      packet_count_ == static_cast<std::uint64_t>(options_.encoder_jump_at)) {
    basic.left_encoder = static_cast<std::uint16_t>(basic.left_encoder + 30000);
    basic.right_encoder = static_cast<std::uint16_t>(basic.right_encoder + 30000);
  }
  std::vector<std::uint8_t> bytes =
      options_.sensor_data ? kobuki::EncodePacket({kobuki::EncodeBasicSensorData(basic),
                                                   kobuki::EncodeInertialSensorData(inertial)})
                           : kobuki::EncodePacket({UnknownSubPayload()});
  const bool corrupt =
      options_.corrupt_every_n > 0 && packet_count_ % options_.corrupt_every_n == 0;
  if (corrupt) bytes[7] ^= 0x10;  // a bit of the bumper byte: only the checksum can tell
  std::size_t garbage = 0;
  if (options_.garbage_every_n > 0 && packet_count_ % options_.garbage_every_n == 0) {
    const std::uint8_t junk[5] = {0x00, 0x55, 0x13, 0xFF, 0x55};  // no 0xAA: cannot start a header
    bytes.insert(bytes.begin(), junk, junk + 5);
    garbage = 5;
  }
  const ssize_t n = ::write(master_fd_, bytes.data(), bytes.size());
  std::lock_guard<std::mutex> lock(mutex_);
  if (n == static_cast<ssize_t>(bytes.size())) {
    ++stats_.packets_sent;
    if (corrupt) ++stats_.packets_corrupted;
    stats_.garbage_bytes += garbage;
  } else {
    ++stats_.packets_unread;  // buffer full (no reader) or a short write the driver resyncs on
  }
}

}  // namespace testbed::drivers
