// Options of the simulated proprioceptive sensors: wheel encoders and the yaw gyro. The models
// themselves live in wheel_encoders.hpp and gyro_model.hpp.
#pragma once

namespace testbed::sim {

/// Wheel encoders: integer 16-bit ticks derived from the wheel joints' angles, so wheel slip
/// produced by the contact physics appears as odometry error. Systematic errors are physical: the
/// simulated wheels are built mis-sized with respect to the nominal profile, the odometry (using
/// the profile) then drifts.
struct EncoderOptions {
  double rate_hz = 50.0;            ///< Hz, sample rate (Kobuki: 50 Hz)
  double left_radius_scale = 1.0;   ///< physical / nominal left wheel radius (1.0: exact)
  double right_radius_scale = 1.0;  ///< physical / nominal right wheel radius (1.0: exact)
  double track_scale = 1.0;         ///< physical / nominal track width (1.0: exact)
  double tick_noise_fraction =
      0.0;  ///< stddev of the relative error of each tick increment (0: off)
};

/// Yaw gyro: measured = (1 + scale_error) * true_rate + bias + white noise; the bias follows a
/// random walk. Continuous-time densities are discretised with the sample period dt: white noise
/// stddev `noise_density / sqrt(dt)`, bias step stddev `bias_walk * sqrt(dt)`.
struct GyroOptions {
  double rate_hz = 100.0;       ///< Hz, sample rate
  double noise_density = 0.0;   ///< rad/s/sqrt(Hz), white rate noise (0: off)
  double initial_bias = 0.0;    ///< rad/s, bias at t = 0
  double bias_walk = 0.0;       ///< rad/s/sqrt(s), bias random-walk intensity (0: constant bias)
  double scale_error = 0.0;     ///< dimensionless scale-factor error (0.01 = reads 1% high)
  bool integrate_angle = true;  ///< also report the integrated heading (as Kobuki's gyro does)
};

}  // namespace testbed::sim
