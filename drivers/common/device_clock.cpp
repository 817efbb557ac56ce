#include "drivers/common/device_clock.hpp"

#include <cassert>
#include <chrono>

namespace testbed::drivers {

CounterUnwrapper::CounterUnwrapper(int bits)
    : mask_(bits >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << bits) - 1) {
  assert(bits >= 1 && bits <= 63);
}

std::int64_t CounterUnwrapper::Unwrap(std::uint64_t raw) {
  raw &= mask_;
  if (!started_) {
    started_ = true;
    last_raw_ = raw;
    total_ = static_cast<std::int64_t>(raw);
    return total_;
  }
  // Forward distance modulo the counter's range.
  const std::uint64_t step = (raw - last_raw_) & mask_;
  total_ += static_cast<std::int64_t>(step);
  last_raw_ = raw;
  return total_;
}

std::int64_t DeviceClockMapper::Map(std::int64_t device_ns, std::int64_t arrival_ns) {
  if (started_ && device_ns < last_device_ns_) {
    ++restarts_;
    started_ = false;
  }
  const std::int64_t candidate = arrival_ns - device_ns;
  if (!started_) {
    offset_ns_ = candidate;
    started_ = true;
  } else {
    const double allowed = max_drift_ * static_cast<double>(device_ns - last_device_ns_);
    const std::int64_t relaxed = offset_ns_ + static_cast<std::int64_t>(allowed);
    offset_ns_ = candidate < relaxed ? candidate : relaxed;
  }
  last_device_ns_ = device_ns;
  std::int64_t stamp = device_ns + offset_ns_;
  if (has_stamp_ && stamp <= last_stamp_ns_) stamp = last_stamp_ns_ + 1;
  has_stamp_ = true;
  last_stamp_ns_ = stamp;
  return stamp;
}

std::int64_t SteadyClock::NowNs() const {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace testbed::drivers
