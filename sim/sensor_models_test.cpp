// The encoder and gyro models in isolation: tick arithmetic, wrap-around, and the gyro's noise,
// bias and scale statistics against their configured values (seeded; k-sigma bounds from the sample
// size).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "sim/gyro_model.hpp"
#include "sim/wheel_encoders.hpp"

namespace testbed::sim {
namespace {

// Bounds: 5 sigma of the estimator (a seeded test fails by chance with probability < 1e-6).
constexpr double kSigmas = 5.0;

TEST(WheelEncoders, WrapTicksFloorsAndWraps) {
  EXPECT_EQ(WrapTicks(0.0), 0);
  EXPECT_EQ(WrapTicks(0.999), 0);
  EXPECT_EQ(WrapTicks(65535.5), 65535);
  EXPECT_EQ(WrapTicks(65536.0), 0);
  EXPECT_EQ(WrapTicks(70000.2), 70000 - 65536);
  EXPECT_EQ(WrapTicks(-0.5), 65535);
  EXPECT_EQ(WrapTicks(-65537.0), 65535);
}

TEST(WheelEncoders, OneRevolutionIsTicksPerRev) {
  EncoderOptions o;
  WheelEncoderModel enc(o, 2578.33, 7);
  enc.Sample(0, 1.0, -2.0);
  const hal::WheelEncoderSample s = enc.Sample(20'000'000, 1.0 + 2.0 * M_PI, -2.0 - 2.0 * M_PI);
  EXPECT_NEAR(enc.left_count(), 2578.33, 1e-9);
  EXPECT_NEAR(enc.right_count(), -2578.33, 1e-9);
  EXPECT_EQ(s.left_ticks, 2578);
  EXPECT_EQ(s.right_ticks, 65536 - 2579);  // floor(-2578.33) = -2579
  EXPECT_EQ(s.stamp_ns, 20'000'000);
}

TEST(WheelEncoders, SixteenBitDifferencesSurviveWrapAround) {
  EncoderOptions o;
  WheelEncoderModel enc(o, 4096.0, 7);
  hal::WheelEncoderSample prev = enc.Sample(0, 0.0, 0.0);
  double angle = 0.0;
  long total = 0;
  for (int i = 1; i <= 400; ++i) {  // 400 x 0.5 rev = 819200 ticks: wraps 12 times
    angle += M_PI;
    const hal::WheelEncoderSample s = enc.Sample(i, angle, 0.0);
    total += static_cast<std::int16_t>(s.left_ticks - prev.left_ticks);
    prev = s;
  }
  EXPECT_EQ(total, 400 * 2048);
}

TEST(WheelEncoders, SlipScaleAndNoise) {
  EncoderOptions o;
  WheelEncoderModel frozen(o, 4096.0, 7);
  frozen.Sample(0, 0.0, 0.0);
  frozen.Sample(1, 2.0 * M_PI, 2.0 * M_PI, 0.0, 0.5);
  EXPECT_DOUBLE_EQ(frozen.left_count(), 0.0);
  EXPECT_DOUBLE_EQ(frozen.right_count(), 2048.0);

  // Relative tick noise: each increment of 100 ticks gets N(0, (100 sigma)^2).
  o.tick_noise_fraction = 0.02;
  WheelEncoderModel noisy(o, 2.0 * M_PI * 100.0, 11);  // 100 ticks per rad
  noisy.Sample(0, 0.0, 0.0);
  const int n = 20000;
  double sum = 0.0, sum2 = 0.0, last = 0.0;
  for (int i = 1; i <= n; ++i) {
    noisy.Sample(i, i * 1.0, 0.0);
    const double inc = noisy.left_count() - last;
    last = noisy.left_count();
    sum += inc;
    sum2 += inc * inc;
  }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  const double sigma = 100.0 * 0.02;
  EXPECT_NEAR(mean, 100.0, kSigmas * sigma / std::sqrt(n));
  EXPECT_NEAR(sd, sigma, kSigmas * sigma / std::sqrt(2.0 * n));
}

struct Moments {
  double mean = 0.0, sd = 0.0;
};

Moments Of(const std::vector<double>& v) {
  double s = 0.0, s2 = 0.0;
  for (double x : v) s += x;
  const double mean = s / v.size();
  for (double x : v) s2 += (x - mean) * (x - mean);
  return {mean, std::sqrt(s2 / (v.size() - 1))};
}

TEST(GyroModel, ConstantBiasAndWhiteNoiseStatistics) {
  GyroOptions o;
  o.noise_density = 0.005;  // rad/s/sqrt(Hz): white sigma 0.05 rad/s at 100 Hz
  o.initial_bias = 0.01;
  GyroModel gyro(o, 3);
  const int n = 40000;
  std::vector<double> rates;
  for (int i = 0; i < n; ++i) rates.push_back(gyro.Sample(i * 10'000'000LL, 0.0).yaw_rate);
  const double sigma = gyro.white_sigma();
  EXPECT_NEAR(sigma, 0.005 / std::sqrt(0.01), 1e-15);
  const Moments m = Of(rates);
  EXPECT_NEAR(m.mean, 0.01, kSigmas * sigma / std::sqrt(n));
  EXPECT_NEAR(m.sd, sigma, kSigmas * sigma / std::sqrt(2.0 * (n - 1)));
}

TEST(GyroModel, BiasRandomWalkIncrements) {
  GyroOptions o;
  o.bias_walk = 0.001;  // rad/s/sqrt(s)
  GyroModel gyro(o, 5);
  const int n = 40000;
  std::vector<double> steps;
  double last = gyro.bias();
  gyro.Sample(0, 0.0);
  EXPECT_EQ(gyro.bias(), last);  // the first sample uses the initial bias
  for (int i = 1; i <= n; ++i) {
    gyro.Sample(i * 10'000'000LL, 0.0);
    steps.push_back(gyro.bias() - last);
    last = gyro.bias();
  }
  const double step_sigma = 0.001 * std::sqrt(0.01);
  EXPECT_NEAR(gyro.bias_step_sigma(), step_sigma, 1e-18);
  const Moments m = Of(steps);
  EXPECT_NEAR(m.mean, 0.0, kSigmas * step_sigma / std::sqrt(n));
  EXPECT_NEAR(m.sd, step_sigma, kSigmas * step_sigma / std::sqrt(2.0 * (n - 1)));
}

TEST(GyroModel, ScaleErrorAndIntegratedAngle) {
  GyroOptions o;
  o.scale_error = 0.02;
  GyroModel gyro(o, 1);
  hal::GyroSample s;
  for (int i = 0; i < 100; ++i) s = gyro.Sample(i * 10'000'000LL, 0.5);
  EXPECT_DOUBLE_EQ(s.yaw_rate, 0.51);
  ASSERT_TRUE(s.has_angle);
  EXPECT_NEAR(s.yaw_angle, 0.51 * 100 * 0.01, 1e-12);
}

TEST(GyroModel, SameSeedSameSamplesDifferentSeedDifferent) {
  GyroOptions o;
  o.noise_density = 0.005;
  o.bias_walk = 0.001;
  GyroModel a(o, 42), b(o, 42), c(o, 43);
  bool any_difference = false;
  for (int i = 0; i < 1000; ++i) {
    const double ra = a.Sample(i, 0.1).yaw_rate, rb = b.Sample(i, 0.1).yaw_rate;
    EXPECT_EQ(ra, rb);
    any_difference |= ra != c.Sample(i, 0.1).yaw_rate;
  }
  EXPECT_TRUE(any_difference);
}

}  // namespace
}  // namespace testbed::sim
