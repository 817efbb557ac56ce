#include "sim/wheel_encoders.hpp"

#include <cmath>

namespace testbed::sim {

std::uint16_t WrapTicks(double count) {
  const auto whole = static_cast<std::int64_t>(std::floor(count));
  return static_cast<std::uint16_t>(static_cast<std::uint64_t>(whole) & 0xFFFFu);
}

WheelEncoderModel::WheelEncoderModel(const EncoderOptions& options, double ticks_per_rev,
                                     std::uint64_t seed)
    : options_(options), ticks_per_rad_(ticks_per_rev / (2.0 * M_PI)), rng_(seed) {}

hal::WheelEncoderSample WheelEncoderModel::Sample(std::int64_t stamp_ns, double left_angle,
                                                  double right_angle, double left_scale,
                                                  double right_scale) {
  if (!started_) {
    started_ = true;
    last_left_ = left_angle;
    last_right_ = right_angle;
  }
  const double sigma = options_.tick_noise_fraction;
  auto increment = [&](double angle, double* last, double scale) {
    double ticks = (angle - *last) * ticks_per_rad_ * scale;
    *last = angle;
    if (sigma > 0.0) ticks *= 1.0 + sigma * rng_.Gaussian();
    return ticks;
  };
  left_count_ += increment(left_angle, &last_left_, left_scale);
  right_count_ += increment(right_angle, &last_right_, right_scale);
  hal::WheelEncoderSample s;
  s.stamp_ns = stamp_ns;
  s.left_ticks = WrapTicks(left_count_);
  s.right_ticks = WrapTicks(right_count_);
  return s;
}

}  // namespace testbed::sim
