// Device timestamps on the robot clock. A device stamps its data with its own counter (Kobuki:
// 16-bit milliseconds; OpenNI2: microseconds); the HAL wants `stamp_ns` on the robot clock
// (hal::Clock). CounterUnwrapper turns a wrapping counter into a monotonic count; DeviceClockMapper
// maps device time to robot time from the arrival times of the data.
#pragma once

#include <cstdint>

#include "hal/devices.hpp"

namespace testbed::drivers {

/// Unwraps an unsigned counter of `bits` bits (1..63) into a monotonically non-decreasing count,
/// assuming fewer than 2^(bits-1) counts between consecutive readings (a forward step: Kobuki's
/// 16-bit millisecond counter wraps every 65.5 s, its packets come every 20 ms).
class CounterUnwrapper {
 public:
  explicit CounterUnwrapper(int bits);
  /// The unwrapped count for `raw` (its low `bits` bits are used). The first call returns `raw`.
  /// A step backwards (more than half the range forward) counts as a forward wrap.
  std::int64_t Unwrap(std::uint64_t raw);
  void Reset() { started_ = false; }

 private:
  std::uint64_t mask_;
  bool started_ = false;
  std::uint64_t last_raw_ = 0;
  std::int64_t total_ = 0;
};

/// Maps device time to robot time: stamp = device_ns + offset. The offset is the smallest
/// (arrival - device) seen, i.e. the least-delayed sample's, because transport delay (USB, serial,
/// scheduling) only ever adds to the arrival time. It may grow by at most `max_drift` per unit of
/// device time, so a device clock slower than the robot clock is followed; a faster one lowers the
/// minimum by itself. Stamps are strictly increasing.
class DeviceClockMapper {
 public:
  /// `max_drift`: relative rate difference allowed between the clocks (2e-4 = 200 ppm; crystal
  /// oscillators are within ~100 ppm).
  explicit DeviceClockMapper(double max_drift = 2e-4) : max_drift_(max_drift) {}

  /// Robot-clock stamp (ns) for a sample with device time `device_ns`, received at robot time
  /// `arrival_ns`. A device time that goes backwards (a device restart) restarts the mapping.
  std::int64_t Map(std::int64_t device_ns, std::int64_t arrival_ns);
  void Reset() { started_ = false; }
  /// Current offset (robot - device), ns. Valid after the first Map().
  std::int64_t offset_ns() const { return offset_ns_; }
  /// How many times a backwards device time restarted the mapping.
  int restarts() const { return restarts_; }

 private:
  double max_drift_;
  bool started_ = false;
  std::int64_t offset_ns_ = 0;
  std::int64_t last_device_ns_ = 0;
  std::int64_t last_stamp_ns_ = 0;
  bool has_stamp_ = false;  // stamps stay strictly increasing across restarts
  int restarts_ = 0;
};

/// The host's monotonic clock as the robot clock (a real robot's clock; CLOCK_MONOTONIC).
class SteadyClock : public hal::Clock {
 public:
  std::int64_t NowNs() const override;
};

}  // namespace testbed::drivers
