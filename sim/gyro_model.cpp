#include "sim/gyro_model.hpp"

#include <cmath>

#include "slam/pose2.hpp"

namespace testbed::sim {

GyroModel::GyroModel(const GyroOptions& options, std::uint64_t seed)
    : options_(options), dt_(1.0 / options.rate_hz), rng_(seed), bias_(options.initial_bias) {}

double GyroModel::white_sigma() const { return options_.noise_density / std::sqrt(dt_); }
double GyroModel::bias_step_sigma() const { return options_.bias_walk * std::sqrt(dt_); }

hal::GyroSample GyroModel::Sample(std::int64_t stamp_ns, double true_rate) {
  if (started_ && options_.bias_walk > 0.0) bias_ += bias_step_sigma() * rng_.Gaussian();
  started_ = true;
  double rate = (1.0 + options_.scale_error) * true_rate + bias_;
  if (options_.noise_density > 0.0) rate += white_sigma() * rng_.Gaussian();
  angle_ = slam::NormalizeAngle(angle_ + rate * dt_);
  hal::GyroSample s;
  s.stamp_ns = stamp_ns;
  s.yaw_rate = rate;
  s.has_angle = options_.integrate_angle;
  s.yaw_angle = options_.integrate_angle ? angle_ : 0.0;
  return s;
}

}  // namespace testbed::sim
