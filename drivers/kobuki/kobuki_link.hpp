// Internal to the Kobuki driver: the serial port, its reader thread and the sample queues that
// KobukiBase and its gyro share. Thread-safe: the reader thread fills, the mapping thread takes.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "drivers/common/device_clock.hpp"
#include "drivers/kobuki/kobuki_base.hpp"
#include "drivers/kobuki/kobuki_codec.hpp"
#include "hal/devices.hpp"

namespace testbed::drivers {

class KobukiLink {
 public:
  /// Opens and configures the port, starts the reader thread, waits for the first valid packet.
  static std::shared_ptr<KobukiLink> Open(const KobukiOptions& options, const hal::Clock* clock,
                                          std::string* error);
  ~KobukiLink();
  KobukiLink(const KobukiLink&) = delete;
  KobukiLink& operator=(const KobukiLink&) = delete;

  hal::ReadStatus TakeEncoders(std::int64_t until_ns, std::vector<hal::WheelEncoderSample>* out);
  hal::ReadStatus TakeGyro(std::int64_t until_ns, std::vector<hal::GyroSample>* out);
  void SetCommand(const kobuki::BaseControl& command);
  std::string LastError() const;
  KobukiStats Stats() const;

 private:
  using SteadyTime = std::chrono::steady_clock::time_point;

  KobukiLink(const KobukiOptions& options, const hal::Clock* clock, int fd, int wake_read,
             int wake_write);
  bool WaitForFirstPacket(std::string* error);
  void Run();
  bool ReadAvailable();  // false after a failure
  // True when the packet carried encoder data (what keeps the link alive).
  bool HandlePacket(const kobuki::Packet& packet, std::int64_t arrival_ns);
  bool WriteCommandIfDue(SteadyTime now);
  void Fail(const std::string& message);
  // The connect timeout's or the data timeout's message, with the decoder's counts.
  std::string NoPacketMessage(std::uint64_t discarded_bytes, std::uint64_t bad_checksums) const;
  void Wake();

  const KobukiOptions options_;
  SteadyClock own_clock_;
  const hal::Clock* clock_;  // robot clock for stamps (own_clock_ when none was given)
  const int fd_;
  const int wake_read_, wake_write_;  // self-pipe: wakes the reader for a new command or to stop

  mutable std::mutex mutex_;  // guards everything below up to the reader-only section
  std::condition_variable first_packet_;
  std::deque<hal::WheelEncoderSample> encoders_;
  std::deque<hal::GyroSample> gyro_;
  bool got_packet_ = false;
  bool failed_ = false;
  std::string error_;
  std::optional<kobuki::BaseControl> command_;
  bool command_dirty_ = false;
  KobukiStats stats_;

  // Reader thread only.
  kobuki::PacketDecoder decoder_{kobuki::Direction::kFeedback};
  CounterUnwrapper timestamp_unwrapper_{16};
  DeviceClockMapper clock_mapper_;
  bool have_yaw_ = false;
  bool have_ticks_ = false;  // the last accepted encoder sample, for the jump check
  hal::WheelEncoderSample last_ticks_;
  double last_raw_yaw_ = 0.0;  // rad, as received (wrapped)
  double yaw_ = 0.0;           // rad, unwrapped
  std::int64_t last_stamp_ns_ = 0;
  SteadyTime last_valid_packet_;
  SteadyTime next_command_;

  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace testbed::drivers
