// Odometry: eq. (2)-(4) by hand, 16-bit wrap-around, gyro heading (rate and angle), gyro gaps, and
// a synthetic slipping run on which gyro fusion beats wheel-only heading by a derived margin.
#include "hal/odometry.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace testbed::hal {
namespace {

constexpr std::int64_t kMs = 1000000;

WheelGeometry Geometry() { return {0.035, 0.23, 2578.33}; }  // Kobuki-like
double MetresPerTick(const WheelGeometry& g) {
  return 2 * M_PI * g.wheel_radius / g.ticks_per_revolution;
}

TEST(Odometry, TickDeltaWrapsAround) {
  EXPECT_EQ(TickDelta(65530, 4), 10);
  EXPECT_EQ(TickDelta(4, 65530), -10);
  EXPECT_EQ(TickDelta(100, 100), 0);
  EXPECT_EQ(TickDelta(0, 32767), 32767);
  EXPECT_EQ(TickDelta(32767, 0), -32767);
}

TEST(Odometry, StraightTurnInPlaceAndOneArcStepByHand) {
  const WheelGeometry g = Geometry();
  const double m = MetresPerTick(g);
  OdometryOptions o;
  o.max_wheel_speed = 0.0;  // the hand-checked steps are faster than a base drives (6.5 m/s)
  {
    WheelOdometry odo(g, o);
    ASSERT_TRUE(odo.AddEncoders({0, 65000, 65000}));
    ASSERT_TRUE(odo.AddEncoders({20 * kMs, 1000, 1000}));  // +1536 ticks each, across the wrap
    const slam::Pose2 p = odo.Reading(20 * kMs).pose;
    EXPECT_NEAR(p.x, 1536 * m, 1e-12);
    EXPECT_NEAR(p.y, 0.0, 1e-12);
    EXPECT_NEAR(p.theta, 0.0, 1e-12);
    EXPECT_EQ(odo.Reading(25 * kMs).stamp_ns, 25 * kMs);
  }
  {
    WheelOdometry odo(g, o);
    ASSERT_TRUE(odo.AddEncoders({0, 0, 0}));
    ASSERT_TRUE(odo.AddEncoders({20 * kMs, static_cast<std::uint16_t>(-300), 300}));
    const slam::Pose2 p = odo.Latest().pose;
    EXPECT_NEAR(p.x, 0.0, 1e-12);
    EXPECT_NEAR(p.theta, 600 * m / g.track_width, 1e-12);  // eq. (3)
  }
  {
    // One step with s_l = 100 m_t, s_r = 140 m_t: delta_s = 120 m_t (eq. (4)), delta_theta =
    // 40 m_t / L (eq. (3)), x = delta_s cos(delta_theta / 2), y = delta_s sin(delta_theta / 2) (eq.
    // (2)).
    WheelOdometry odo(g, o);
    ASSERT_TRUE(odo.AddEncoders({0, 0, 0}));
    ASSERT_TRUE(odo.AddEncoders({20 * kMs, 100, 140}));
    const slam::Pose2 p = odo.Latest().pose;
    const double ds = 120 * m, dth = 40 * m / g.track_width;
    EXPECT_NEAR(p.x, ds * std::cos(dth / 2), 1e-12);
    EXPECT_NEAR(p.y, ds * std::sin(dth / 2), 1e-12);
    EXPECT_NEAR(p.theta, dth, 1e-12);
  }
}

// A 30 Hz frame between 50 Hz encoder samples: the reading is the pose at the frame's time, not
// at the last sample's. An arc at constant wheel speeds (s_l = 100, s_r = 140 ticks per 20 ms)
// is the same arc at every instant, so a fraction f of the interval after (or before) the last
// sample is f of the interval's motion from it (1 + f of it from the sample before).
TEST(Odometry, ReadingIsThePoseAtTheScansTime) {
  const WheelGeometry g = Geometry();
  const double m = MetresPerTick(g);
  OdometryOptions o;
  WheelOdometry odo(g, o);
  ASSERT_TRUE(odo.AddEncoders({0, 0, 0}));
  ASSERT_TRUE(odo.AddEncoders({20 * kMs, 100, 140}));
  ASSERT_TRUE(odo.AddEncoders({40 * kMs, 200, 280}));
  // The pose on the arc after t seconds (eq. (2)-(4) for one step of the same wheel speeds).
  auto on_arc = [&](double t_ms) {
    const double ds = 120 * m * t_ms / 20.0, dth = 40 * m / g.track_width * t_ms / 20.0;
    const double r = ds / dth;
    return slam::Pose2{r * std::sin(dth), r * (1.0 - std::cos(dth)), dth};
  };
  for (const double t_ms : {30.0, 40.0, 47.0, 60.0}) {
    SCOPED_TRACE(t_ms);
    const slam::OdometryReading r = odo.Reading(static_cast<std::int64_t>(t_ms * kMs));
    const slam::Pose2 truth = on_arc(t_ms);
    // The midpoint rule's chord is ds (dth / 2)^2 / 6 = 1e-7 m longer than the arc's per 20 ms
    // step (ds = 1.0 cm, dth = 0.015 rad); over the three steps, within 1e-6 m.
    EXPECT_NEAR(r.pose.x, truth.x, 1e-6);
    EXPECT_NEAR(r.pose.y, truth.y, 1e-6);
    EXPECT_NEAR(r.pose.theta, truth.theta, 1e-12);
    EXPECT_EQ(r.stamp_ns, static_cast<std::int64_t>(t_ms * kMs));
  }
  // More than one interval from the last sample: the last sample's pose.
  EXPECT_EQ(odo.Reading(61 * kMs).pose.x, odo.Latest().pose.x);
  EXPECT_EQ(odo.Reading(19 * kMs).pose.x, odo.Latest().pose.x);
  // After a dropout (an interval over kMaxScanTimeIntervalNs) no rate is taken from it.
  ASSERT_TRUE(odo.AddEncoders({200 * kMs, 300, 420}));
  EXPECT_EQ(odo.Reading(210 * kMs).pose.x, odo.Latest().pose.x);
}

// With the gyro, the heading at the frame's time is the gyro's (its samples reach the frame).
TEST(Odometry, ReadingTakesTheHeadingAtTheScansTimeFromTheGyro) {
  const WheelGeometry g = Geometry();
  OdometryOptions o;
  WheelOdometry odo(g, o);
  for (int k = 0; k <= 6; ++k) {  // 100 Hz, 0.5 rad/s, to 60 ms
    GyroSample s;
    s.stamp_ns = k * 10 * kMs;
    s.yaw_rate = 0.5;
    ASSERT_TRUE(odo.AddGyro(s));
  }
  ASSERT_TRUE(odo.AddEncoders({0, 0, 0}));
  ASSERT_TRUE(odo.AddEncoders({20 * kMs, 100, 100}));
  ASSERT_TRUE(odo.AddEncoders({40 * kMs, 200, 200}));
  EXPECT_NEAR(odo.Latest().pose.theta, 0.5 * 0.040, 1e-12);
  EXPECT_NEAR(odo.Reading(55 * kMs).pose.theta, 0.5 * 0.055, 1e-12);
}

TEST(Odometry, GyroRateAndAngleSupplyDeltaTheta) {
  const WheelGeometry g = Geometry();
  for (bool angle : {false, true}) {
    OdometryOptions o;
    WheelOdometry odo(g, o);
    // Wheels report straight motion; the gyro turns at 0.5 rad/s (100 Hz). Over 1 s: 0.5 rad.
    const double rate = 0.5;
    for (int k = 0; k <= 100; ++k) {
      GyroSample s{k * 10 * kMs, rate, angle, slam::NormalizeAngle(3.0 + rate * k * 0.01)};
      ASSERT_TRUE(odo.AddGyro(s));
      if (k % 2 == 0) {
        const auto ticks = static_cast<std::uint16_t>(k * 10);
        ASSERT_TRUE(odo.AddEncoders({k * 10 * kMs, ticks, ticks}));
      }
    }
    EXPECT_NEAR(odo.Latest().pose.theta, 0.5, 1e-9) << (angle ? "angle" : "rate");
    EXPECT_EQ(odo.gyro_intervals(), 50);
    EXPECT_EQ(odo.wheel_intervals(), 0);
  }
}

TEST(Odometry, UseGyroOffIgnoresTheGyroAndCalibrationApplies) {
  const WheelGeometry g = Geometry();
  OdometryOptions o;
  o.use_gyro = false;
  WheelOdometry wheels(g, o);
  o.use_gyro = true;
  o.gyro_bias = 0.1;
  o.gyro_scale = 2.0;
  WheelOdometry calibrated(g, o);
  for (int k = 0; k <= 10; ++k) {
    for (WheelOdometry* odo : {&wheels, &calibrated}) {
      ASSERT_TRUE(odo->AddGyro({k * 100 * kMs, 0.35, false, 0.0}));
      ASSERT_TRUE(odo->AddEncoders({k * 100 * kMs, 0, 0}));
    }
  }
  EXPECT_EQ(wheels.Latest().pose.theta, 0.0);
  EXPECT_NEAR(calibrated.Latest().pose.theta, 2.0 * (0.35 - 0.1) * 1.0, 1e-9);
}

TEST(Odometry, GyroGapFallsBackToTheWheels) {
  const WheelGeometry g = Geometry();
  const double m = MetresPerTick(g);
  OdometryOptions o;
  o.gyro_max_gap = 0.2;
  WheelOdometry odo(g, o);
  ASSERT_TRUE(odo.AddGyro({0, 0.0, false, 0.0}));
  ASSERT_TRUE(odo.AddEncoders({0, 0, 0}));
  // No gyro for 1 s while the wheels turn in place by 2 * 100 ticks.
  ASSERT_TRUE(odo.AddEncoders({1000 * kMs, static_cast<std::uint16_t>(-100), 100}));
  EXPECT_NEAR(odo.Latest().pose.theta, 200 * m / g.track_width, 1e-12);
  EXPECT_EQ(odo.wheel_intervals(), 1);
}

TEST(Odometry, RejectsOutOfOrderSamplesAndAMissingAngle) {
  OdometryOptions o;
  o.gyro_source = GyroSource::kAngle;
  WheelOdometry odo(Geometry(), o);
  EXPECT_FALSE(odo.AddGyro({0, 0.1, false, 0.0}));
  EXPECT_NE(odo.LastError().find("angle"), std::string::npos);
  ASSERT_TRUE(odo.AddEncoders({10 * kMs, 0, 0}));
  EXPECT_FALSE(odo.AddEncoders({5 * kMs, 0, 0}));
  EXPECT_NE(odo.LastError().find("older"), std::string::npos);
  EXPECT_NE(ValidateOdometry({0.0, 0.23, 100}, o), "");
  EXPECT_NE(ValidateOdometry({0.03, -1.0, 100}, o), "");
  EXPECT_EQ(ValidateOdometry(Geometry(), o), "");
}

// A base drives 4 legs of 2 m and 4 in-place quarter turns (0.5 m/s, 1 rad/s). While turning, the
// left wheel slips: its encoder reports 15 % more travel than the wheel really made on the floor (a
// wet floor spot). The gyro (100 Hz) has a constant bias b and white noise sigma per sample.
// Encoders at 50 Hz. Wheel-only heading is off by the slip: each turn of pi/2 over the wheels'
// lever reads 0.15 * s_l / L more, with s_l = (pi/2) L / 2 => 0.15 * pi / 4 per turn, 0.471 rad
// after four. Gyro heading error: b T + noise; the noise of a trapezoidal integral of n samples of
// stddev sigma is at most sigma dt sqrt(n) (stddev), so |error| < |b| T + 5 sigma dt sqrt(n) with
// overwhelming odds.
// issue 13: an encoder count no base makes (a corrupt packet that passed its checksum, a counter
// reset) is taken as no wheel motion and counted; the gyro's turn over that interval still
// counts, and the wheels' next steps integrate from the new count. A slow step after a long gap
// is no jump.
TEST(Odometry, AWheelJumpFasterThanTheBaseCanDriveIsNoMotion) {
  const WheelGeometry g = Geometry();
  const double m = MetresPerTick(g);
  WheelOdometry odo(g, OdometryOptions{});
  ASSERT_TRUE(odo.AddEncoders({0, 0, 0}));
  ASSERT_TRUE(odo.AddEncoders({20 * kMs, 100, 100}));      // 0.43 m/s
  ASSERT_TRUE(odo.AddEncoders({40 * kMs, 30100, 30100}));  // +30000 ticks: 2.56 m in 20 ms
  ASSERT_TRUE(odo.AddEncoders({60 * kMs, 30200, 30200}));  // driving on
  EXPECT_EQ(odo.rejected_jumps(), 1);
  EXPECT_NEAR(odo.Latest().pose.x, 200 * m, 1e-12);
  ASSERT_TRUE(odo.AddEncoders({1060 * kMs, 30200 + 8200, 30200 + 8200}));  // 0.7 m in 1 s
  EXPECT_EQ(odo.rejected_jumps(), 1);
  EXPECT_NEAR(odo.Latest().pose.x, (200 + 8200) * m, 1e-9);
  // With the gyro, the rejected interval still turns by the gyro's angle.
  WheelOdometry fused(g, OdometryOptions{});
  ASSERT_TRUE(fused.AddGyro({0, 0.0, true, 0.0}));
  ASSERT_TRUE(fused.AddEncoders({0, 0, 0}));
  ASSERT_TRUE(fused.AddGyro({20 * kMs, 0.0, true, 0.1}));
  ASSERT_TRUE(fused.AddEncoders({20 * kMs, 30000, 30000}));
  EXPECT_EQ(fused.rejected_jumps(), 1);
  EXPECT_NEAR(fused.Latest().pose.x, 0.0, 1e-12);
  EXPECT_NEAR(fused.Latest().pose.theta, 0.1, 1e-9);
  OdometryOptions bad;
  bad.max_wheel_speed = -1.0;
  EXPECT_NE(ValidateOdometry(g, bad).find("max_wheel_speed"), std::string::npos);
}

TEST(Odometry, GyroFusionBeatsWheelsOnASlippingRun) {
  const WheelGeometry g = Geometry();
  const double m = MetresPerTick(g), L = g.track_width;
  const double bias = 0.002, sigma = 0.01, dt = 0.01, slip = 0.15;
  std::mt19937_64 rng(42);
  std::normal_distribution<double> noise(0.0, sigma);

  OdometryOptions fused_options;
  OdometryOptions wheel_options;
  wheel_options.use_gyro = false;
  WheelOdometry fused(g, fused_options), wheels(g, wheel_options);

  slam::Pose2 truth;
  double left_m = 0.0, right_m = 0.0;  // encoder-reported travel (metres, continuous)
  std::int64_t t = 0;
  int samples = 0;
  const auto step = [&](double v, double w, bool slipping) {
    // 10 ms of true motion, then gyro sample; encoders every second step.
    const double vl = v - w * L / 2, vr = v + w * L / 2;
    left_m += vl * dt * (slipping ? 1.0 + slip : 1.0);
    right_m += vr * dt;
    const double mid = truth.theta + 0.5 * w * dt;
    truth.x += v * dt * std::cos(mid);
    truth.y += v * dt * std::sin(mid);
    truth.theta = slam::NormalizeAngle(truth.theta + w * dt);
    t += 10 * kMs;
    const GyroSample gs{t, w + bias + noise(rng), false, 0.0};
    ASSERT_TRUE(fused.AddGyro(gs));
    ++samples;
    if ((t / (10 * kMs)) % 2 == 0) {
      const WheelEncoderSample es{t, static_cast<std::uint16_t>(std::llround(left_m / m) & 0xffff),
                                  static_cast<std::uint16_t>(std::llround(right_m / m) & 0xffff)};
      ASSERT_TRUE(fused.AddEncoders(es));
      ASSERT_TRUE(wheels.AddEncoders(es));
    }
  };
  ASSERT_TRUE(fused.AddGyro({0, bias, false, 0.0}));
  ASSERT_TRUE(fused.AddEncoders({0, 0, 0}));
  ASSERT_TRUE(wheels.AddEncoders({0, 0, 0}));
  for (int leg = 0; leg < 4; ++leg) {
    for (int k = 0; k < 400; ++k) step(0.5, 0.0, false);             // 2 m in 4 s
    for (int k = 0; k < 157; ++k) step(0.0, M_PI / 2 / 1.57, true);  // pi/2 in 1.57 s
  }
  const double T = t * 1e-9;
  const double fused_err = std::abs(slam::NormalizeAngle(fused.Latest().pose.theta - truth.theta));
  const double wheel_err = std::abs(slam::NormalizeAngle(wheels.Latest().pose.theta - truth.theta));
  const double gyro_bound = bias * T + 5 * sigma * dt * std::sqrt(static_cast<double>(samples));
  const double slip_error = 4 * slip * M_PI / 4;
  EXPECT_NEAR(wheel_err, slip_error, 0.01) << "the slip model itself";
  EXPECT_LT(fused_err, gyro_bound);
  EXPECT_LT(fused_err * 5, wheel_err);
  // Position follows heading: after the loop the fused estimate returns near the start, the wheels
  // not.
  const double fused_pos =
      std::hypot(fused.Latest().pose.x - truth.x, fused.Latest().pose.y - truth.y);
  const double wheel_pos =
      std::hypot(wheels.Latest().pose.x - truth.x, wheels.Latest().pose.y - truth.y);
  EXPECT_LT(fused_pos, wheel_pos);
  RecordProperty("fused_heading_error_rad", std::to_string(fused_err));
  RecordProperty("wheel_heading_error_rad", std::to_string(wheel_err));
}

}  // namespace
}  // namespace testbed::hal
