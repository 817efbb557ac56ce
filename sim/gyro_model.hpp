// Simulated yaw gyro: scale-factor error, a bias that follows a random walk, white rate noise; it
// can also integrate its own heading (Kobuki's factory-calibrated gyro reports both).
#pragma once

#include <cstdint>

#include "hal/sensor_data.hpp"
#include "sim/sensor_models.hpp"
#include "slam/random.hpp"

namespace testbed::sim {

class GyroModel {
 public:
  GyroModel(const GyroOptions& options, std::uint64_t seed);

  /// One sample of the true body yaw rate (rad/s). Per sample, with dt = 1 / rate_hz:
  ///   bias += bias_walk * sqrt(dt) * N(0, 1)           (from the second sample on)
  ///   rate  = (1 + scale_error) * true_rate + bias + noise_density / sqrt(dt) * N(0, 1)
  ///   angle += rate * dt                               (reported when integrate_angle)
  hal::GyroSample Sample(std::int64_t stamp_ns, double true_rate);

  double bias() const { return bias_; }  ///< rad/s, current bias
  double dt() const { return dt_; }      ///< s, sample period
  double white_sigma() const;            ///< rad/s, per-sample white-noise stddev
  double bias_step_sigma() const;        ///< rad/s, per-sample bias random-walk step stddev

 private:
  GyroOptions options_;
  double dt_;
  slam::RandomStream rng_;
  bool started_ = false;
  double bias_;
  double angle_ = 0.0;
};

}  // namespace testbed::sim
