// The Kobuki base over a serial port, as hal::Base (wheel encoders, velocity commands) and
// hal::Gyro (its factory-calibrated yaw gyro). A reader thread owns the port: it decodes the 50 Hz
// feedback stream, stamps every sample on the robot clock and queues it; the mapping thread only
// takes queued samples and posts commands, so it never waits on the serial line.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "hal/devices.hpp"

namespace testbed::drivers {

struct KobukiOptions {
  std::string port = "/dev/kobuki";  ///< serial device (udev symlink, /dev/ttyUSB0, emulator's pty)
  int baud = 115200;                 ///< bits/s; the Kobuki talks 115200 8N1
  double wheel_base_m = 0.230;       ///< m, distance between the wheels (base control radius math)
  int connect_timeout_ms = 1000;     ///< ms: no valid packet this long after opening -> open fails
  /// ms: no packet with encoder data this long -> disconnected (kError); packets that carry no
  /// sensor data (valid checksum, unknown or other sub-payloads) do not keep the link alive.
  int data_timeout_ms = 500;
  int command_period_ms = 100;    ///< ms: the last command is re-sent this often once one was set
  int max_queued_samples = 3000;  ///< per stream; older samples dropped beyond (60 s at 50 Hz)
  double max_clock_drift = 2e-4;  ///< device vs robot clock rate difference followed (200 ppm)
  /// ticks/s: an encoder step faster than this is a corrupt packet (the XOR checksum lets some
  /// through) and is dropped, counted in KobukiStats::rejected_jumps. The Kobuki's top speed,
  /// 0.7 m/s, is about 8,200 ticks/s (11,724 ticks/m); the default leaves 2.4x.
  double max_ticks_per_second = 20000.0;
};

/// Counters for logs and tests.
struct KobukiStats {
  std::uint64_t packets = 0;          ///< valid feedback packets
  std::uint64_t bad_checksums = 0;    ///< packets rejected by the checksum
  std::uint64_t discarded_bytes = 0;  ///< bytes skipped while resynchronising
  std::uint64_t malformed = 0;        ///< packets with inconsistent sub-payloads
  std::uint64_t dropped_samples = 0;  ///< samples dropped because nobody read them (queue full)
  std::uint64_t commands_sent = 0;    ///< base control packets written
  std::uint64_t rejected_jumps =
      0;  ///< encoder samples dropped: a step beyond max_ticks_per_second
  std::uint64_t packets_without_data = 0;  ///< valid packets with no encoder or gyro data
};

class KobukiLink;  // the port and its reader thread, shared by the base and its gyro

/// hal::Base for a Kobuki. Encoder samples: raw 16-bit counters, wrapping, stamped on the robot
/// clock (the Kobuki's millisecond timestamp, unwrapped, mapped through the arrival times).
class KobukiBase : public hal::Base {
 public:
  /// Use MakeKobukiBase.
  KobukiBase(std::shared_ptr<KobukiLink> link, double wheel_base_m);
  ~KobukiBase() override;

  /// On kError (port closed, read error, no data for data_timeout_ms) the samples received before
  /// the failure are still appended once; LastError() says what happened.
  hal::ReadStatus ReadEncoders(std::int64_t until_ns,
                               std::vector<hal::WheelEncoderSample>* out) override;
  /// Sends a base control command (speed, radius) at once and re-sends it every command_period_ms.
  /// Never blocks. Until the first call nothing is sent (another controller may drive the base).
  void SetVelocity(const hal::VelocityCommand& command) override;
  std::string LastError() const override;

  /// The base's gyro (yaw rate, and the integrated heading unwrapped across +-180 degrees). It
  /// shares the port: the link stays open while either object lives.
  std::unique_ptr<hal::Gyro> MakeGyro() const;
  KobukiStats Stats() const;

 private:
  std::shared_ptr<KobukiLink> link_;
  double wheel_base_m_;
};

/// Opens the port, starts the reader and waits up to connect_timeout_ms for the first valid packet.
/// `clock` is the robot clock (must outlive the base); null: the host's monotonic clock. Returns
/// null with `*error` saying what went wrong (cannot open, not a tty, no Kobuki answering on the
/// port).
std::unique_ptr<KobukiBase> MakeKobukiBase(const KobukiOptions& options, const hal::Clock* clock,
                                           std::string* error);
inline std::unique_ptr<KobukiBase> MakeKobukiBase(const KobukiOptions& options,
                                                  std::string* error) {
  return MakeKobukiBase(options, nullptr, error);
}

}  // namespace testbed::drivers
