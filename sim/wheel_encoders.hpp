// Simulated wheel encoders: integer 16-bit tick counters from the wheel joints' angles
// (Kobuki-style, wrapping around), so slip and skid of the contact physics show up as odometry
// error.
#pragma once

#include <cstdint>

#include "hal/sensor_data.hpp"
#include "sim/sensor_models.hpp"
#include "slam/random.hpp"

namespace testbed::sim {

class WheelEncoderModel {
 public:
  /// `ticks_per_rev`: encoder resolution (ticks per wheel revolution); `seed`: the tick-noise
  /// stream.
  WheelEncoderModel(const EncoderOptions& options, double ticks_per_rev, std::uint64_t seed);

  /// Sample at `stamp_ns` from the wheels' joint angles (rad, unwrapped, positive forward). The
  /// first call sets the reference (counters start at 0). `left_scale`/`right_scale` is the
  /// fraction of the true increment the counter registers (1 normally; < 1 during an injected
  /// encoder-slip fault). Counter = floor(accumulated ticks) mod 2^16, accumulated ticks += d_angle
  /// * ticks_per_rev / 2 pi
  /// * scale * (1 + n), n ~ N(0, tick_noise_fraction^2).
  hal::WheelEncoderSample Sample(std::int64_t stamp_ns, double left_angle, double right_angle,
                                 double left_scale = 1.0, double right_scale = 1.0);

  /// Accumulated (unwrapped, fractional) tick counts so far.
  double left_count() const { return left_count_; }
  double right_count() const { return right_count_; }

 private:
  EncoderOptions options_;
  double ticks_per_rad_;
  slam::RandomStream rng_;
  bool started_ = false;
  double last_left_ = 0.0, last_right_ = 0.0;
  double left_count_ = 0.0, right_count_ = 0.0;
};

/// The 16-bit counter value of an unwrapped tick count: floor(count) mod 65536.
std::uint16_t WrapTicks(double count);

}  // namespace testbed::sim
