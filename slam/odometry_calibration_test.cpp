#include "slam/odometry_calibration.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace testbed::slam {
namespace {

OdometryCalibrationOptions On() {
  OdometryCalibrationOptions o;
  o.enabled = true;  // off by default (the lidar profile's)
  return o;
}

// The scale a fit at the evidence cap (1 / 0.002^2) settles to for a true `k`: the prior
// (1 / 0.02^2) still pulls it towards 1 by 1 %.
double Settled(double k) {
  const double cap = 1.0 / (0.002 * 0.002), prior = 1.0 / (0.02 * 0.02);
  return (cap * k + prior) / (cap + prior);
}

// Straight steps of `step` metres by the odometry that the scan measures `k` times as long, with
// information `info` (1/m^2: 1e6 is a millimetre's sigma).
void DriveStraight(OdometryCalibration* c, double metres, double k, double info = 1e6,
                   double step = 0.25) {
  for (double d = 0.0; d < metres - 1e-9; d += step)
    c->Observe({0.0, step, 0.0}, {k * step, info}, {0.0, 0.0});
}

TEST(OdometryCalibration, StartsAtOneAndLeavesTheStepUnchanged) {
  const OdometryCalibration c{On()};
  EXPECT_EQ(c.translation_scale(), 1.0);
  EXPECT_EQ(c.rotation_scale(), 1.0);
  const OdometryDelta u = c.Apply({0.1, 0.3, -0.2});
  EXPECT_NEAR(u.rot1, 0.1, 1e-15);
  EXPECT_EQ(u.trans, 0.3);
  EXPECT_NEAR(u.rot2, -0.2, 1e-15);
}

TEST(OdometryCalibration, IsTheInformationWeightedFitWithItsPrior) {
  OdometryCalibration c{On()};
  // One step: k = (I o s + 1 / 0.02^2) / (I o o + 1 / 0.02^2).
  c.Observe({0.0, 0.25, 0.0}, {0.2525, 1e4}, {0.0, 0.0});
  const double prior = 1.0 / (0.02 * 0.02);
  EXPECT_NEAR(c.translation_scale(), (1e4 * 0.25 * 0.2525 + prior) / (1e4 * 0.0625 + prior), 1e-12);
  EXPECT_EQ(c.rotation_scale(), 1.0);  // no information on the turn
}

TEST(OdometryCalibration, LearnsAScaleTheScanMeasures) {
  OdometryCalibration c{On()};
  DriveStraight(&c, 20.0, 1.01);
  EXPECT_NEAR(c.translation_scale(), Settled(1.01), 1e-9);
  EXPECT_NEAR(c.Apply({0.0, 1.0, 0.0}).trans, c.translation_scale(), 1e-15);
  // Turns left and right of 0.3 rad, the scan measuring 2 % less each way.
  for (int i = 0; i < 100; ++i) {
    const double r = i % 2 == 0 ? 0.3 : -0.3;
    c.Observe({0.0, 0.0, r}, {0.0, 0.0}, {0.98 * r, 1e6});
  }
  EXPECT_NEAR(c.rotation_scale(), Settled(0.98), 1e-9);
}

TEST(OdometryCalibration, WhereTheScanSaysNothingTheScaleStays) {
  OdometryCalibration c{On()};
  DriveStraight(&c, 20.0, 1.01);
  const double k = c.translation_scale();
  // A corridor's length: 100 m of steps with no information, whatever the filter's steps were.
  DriveStraight(&c, 100.0, 1.05, 0.0);
  EXPECT_EQ(c.translation_scale(), k);
}

TEST(OdometryCalibration, NoisyScanEstimatesAreNotABias) {
  // The scan's estimate of each 0.25 m step with 2 cm of noise (information 2500), the truth 3 %
  // beyond the odometry. Weighted least squares of s on o is unbiased for noise in s; its
  // standard deviation after n steps is 1 / sqrt(sum I o^2) = 1 / sqrt(n 156): 0.0008 for 10000
  // steps (no cap), and 4 sd is the tolerance.
  OdometryCalibrationOptions o = On();
  o.min_scale_sigma = 1e-6;
  OdometryCalibration c(o);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 0.02);
  for (int i = 0; i < 10000; ++i)
    c.Observe({0.0, 0.25, 0.0}, {1.03 * 0.25 + noise(rng), 2500.0}, {});
  EXPECT_NEAR(c.translation_scale(), 1.03, 0.0032);
}

TEST(OdometryCalibration, NewEvidenceReplacesOld) {
  OdometryCalibration c{On()};
  DriveStraight(&c, 100.0, 1.03);
  EXPECT_NEAR(c.translation_scale(), Settled(1.03), 1e-9);
  // The evidence is capped at 1 / 0.002^2 = 250000; each step adds 1e6 x 0.0625 = 62500, so
  // every step keeps 250000 / 312500 = 0.8 of the old: after 400 steps, nothing of it.
  DriveStraight(&c, 100.0, 0.99);
  EXPECT_NEAR(c.translation_scale(), Settled(0.99), 1e-9);
}

TEST(OdometryCalibration, ABoundedScale) {
  OdometryCalibration c{On()};
  DriveStraight(&c, 100.0, 1.08);
  EXPECT_DOUBLE_EQ(c.translation_scale(), 1.05);
  DriveStraight(&c, 200.0, 0.92);
  EXPECT_DOUBLE_EQ(c.translation_scale(), 0.95);
}

TEST(OdometryCalibration, AppliesTheTurnScaleToTheTurnNotToADirectionBackwards) {
  OdometryCalibration c{On()};
  for (int i = 0; i < 100; ++i) c.Observe({0.0, 0.0, 0.25}, {}, {0.25 * 1.04, 1e6});
  const double k = c.rotation_scale();
  ASSERT_NEAR(k, Settled(1.04), 1e-9);
  // 5 cm backwards while turning 0.2 rad: rot1 near pi. The turn scales; the direction of travel
  // turns by half of the gain only (scaling rot1 would swing it by 0.04 pi).
  const OdometryDelta raw = DecomposeMotion({0, 0, 0}, {-0.05, -0.005, 0.2});
  const OdometryDelta u = c.Apply(raw);
  EXPECT_NEAR(NormalizeAngle(u.rot1 + u.rot2), k * 0.2, 1e-12);
  EXPECT_NEAR(NormalizeAngle(u.rot1 - raw.rot1), 0.5 * (k - 1.0) * 0.2, 1e-12);
  EXPECT_EQ(u.trans, raw.trans);
}

// The drift term (drift_sigma > 0): a gyro-fused heading that turns at `bias` rad/s.
OdometryCalibrationOptions WithDrift() {
  OdometryCalibrationOptions o = On();
  o.drift_sigma = 0.00175;  // rad/s: 0.1 deg/s
  return o;
}

// Straight steps of 0.25 m each `dt` seconds, the odometry turning by bias * dt, the scan
// measuring no turn with Gaussian scatter `scatter` (rad) while stating a sigma of `stated`.
void DriveWithDrift(OdometryCalibration* c, int steps, double bias, double scatter, double stated,
                    std::mt19937_64* rng, double dt = 0.5) {
  std::normal_distribution<double> noise(0.0, scatter);
  for (int i = 0; i < steps; ++i)
    c->Observe({0.0, 0.25, bias * dt}, {}, {noise(*rng), 1.0 / (stated * stated)}, dt);
}

TEST(OdometryCalibration, WithoutTheDriftTermTheTurnFitIsTheScaleAlone) {
  OdometryCalibration c{On()};
  std::mt19937_64 rng(3);
  DriveWithDrift(&c, 400, 0.001, 0.0005, 0.0005, &rng);
  EXPECT_EQ(c.drift_rate(), 0.0);
  // The scale's fit took the drift for a turn too short (to its 5 % bound, since the scan sees
  // none): a drift is what that fit cannot tell. The turn is the scale's alone, whatever the step's
  // duration.
  const OdometryDelta u = c.Apply({0.0, 0.25, 0.0005}, 0.5);
  EXPECT_NEAR(u.rot1 + u.rot2, c.rotation_scale() * 0.0005, 1e-15);
}

TEST(OdometryCalibration, LearnsAGyroDriftTheScanDoesNotSee) {
  // 0.05 deg/s of bias (8.7e-4 rad/s), the scan's turn scattering by 0.03 deg (5.2e-4 rad)
  // and stating 2 deg, as the tempered likelihood does on the corridor. By the stated
  // information alone, 400 steps would give c an information of 400 dt^2 / (0.035 rad)^2 =
  // 8.2e4 against the prior's 1 / 0.00175^2 = 3.3e5: a fifth of the bias. Measured, the
  // scatter gives 400 dt^2 / (5.2e-4)^2 = 3.7e8, capped at 1 / min_drift_sigma^2 = 1e8: the
  // cap keeps the evidence of the last 110 steps or so, whose scatter gives the estimate a sd of
  // about 1e-4 rad/s (7e-5 measured over 300 seeds); the tolerance is 3e-4, a third of the bias.
  OdometryCalibration c{WithDrift()};
  std::mt19937_64 rng(11);
  const double bias = 0.05 * M_PI / 180.0;
  DriveWithDrift(&c, 400, bias, 0.03 * M_PI / 180.0, 2.0 * M_PI / 180.0, &rng);
  EXPECT_NEAR(c.drift_rate(), -bias, 3e-4);
  EXPECT_NEAR(c.rotation_scale(), 1.0, 1e-3);  // no turn: the scale stays near its prior
  // Applied: a 0.5 s step's turn loses the drift's share of it.
  const OdometryDelta u = c.Apply({0.0, 0.25, bias * 0.5}, 0.5);
  EXPECT_NEAR(NormalizeAngle(u.rot1 + u.rot2), 0.0, 0.5 * 3e-4);
  // The direction of travel turns by half of what the turn gained.
  const double gained = (c.rotation_scale() - 1.0) * bias * 0.5 + c.drift_rate() * 0.5;
  EXPECT_NEAR(u.rot1, 0.5 * gained, 1e-15);
}

TEST(OdometryCalibration, SeparatesTheDriftFromTheTurnScale) {
  // Left and right turns of 0.2 rad (0.5 s each) between straights, the gyro reading turns
  // 2 % short and drifting by 0.05 deg/s; the scan sees the true turns with 0.03 deg of scatter.
  OdometryCalibration c{WithDrift()};
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0.0, 0.03 * M_PI / 180.0);
  const double bias = 0.05 * M_PI / 180.0, k = 1.0 / 0.98, stated = 1.0 / std::pow(0.035, 2);
  for (int i = 0; i < 800; ++i) {
    const double truth = i % 4 == 0 ? 0.2 : (i % 4 == 2 ? -0.2 : 0.0);
    const double odometry = truth / k + bias * 0.5;
    c.Observe({0.0, 0.25, odometry}, {}, {truth + noise(rng), stated}, 0.5);
  }
  // The scale keeps its evidence as the scan states it: 400 turns of 0.2 rad at 816 1/rad^2,
  // I = 400 x 0.04 x 816, against the prior's 1 / 0.02^2, no cap. Its noise: 0.03 deg of scatter
  // over sqrt(400) turns of 0.2 rad, a sd of 1.3e-4; tolerance 5e-4.
  const double information = 400 * 0.04 * stated, prior = 1.0 / (0.02 * 0.02);
  EXPECT_NEAR(c.rotation_scale(), (information * k + prior) / (information + prior), 5e-4);
  EXPECT_NEAR(c.drift_rate(), -bias, 3e-4);
}

TEST(OdometryCalibration, OnALoopScaleAndDriftTogetherTurnAsTheScanSaw) {
  // A loop: every turn to the left (0.2 rad every fourth step of 0.5 s), the gyro reading turns
  // 2 % short, with and without a bias. The scale is learnt slowly (its evidence as stated), and
  // the drift takes up what the scale leaves of the turns too (the form that held on held-out
  // seeds, docs/ROBUSTNESS.md): the rate alone is not the bias then, but the two together turn
  // each stretch of four steps by what the scan measured.
  const double k = 1.0 / 0.98, stated = 1.0 / std::pow(0.035, 2);
  for (const double bias : {0.0, 0.05 * M_PI / 180.0}) {
    SCOPED_TRACE(bias);
    OdometryCalibration c{WithDrift()};
    std::mt19937_64 rng(13);
    std::normal_distribution<double> noise(0.0, 0.03 * M_PI / 180.0);
    for (int i = 0; i < 800; ++i) {
      const double truth = i % 4 == 0 ? 0.2 : 0.0;
      c.Observe({0.0, 0.25, truth / k + bias * 0.5}, {}, {truth + noise(rng), stated}, 0.5);
    }
    double calibrated = 0.0, raw = 0.0;
    for (int i = 0; i < 4; ++i) {
      const double truth = i % 4 == 0 ? 0.2 : 0.0;
      const OdometryDelta u = c.Apply({0.0, 0.25, truth / k + bias * 0.5}, 0.5);
      calibrated += NormalizeAngle(u.rot1 + u.rot2);
      raw += truth / k + bias * 0.5;
    }
    // Measured: the raw stretch errs by -4.0e-3 / -2.3e-3 rad (no bias / 0.05 deg/s), the
    // calibrated one by +6.2e-4 / +6.4e-4 (the rate 1.1e-3 / 2.4e-4 rad/s, the scale 1.012 for
    // 1.020: the priors still pull both). Asserted: within 1e-3, a quarter of the raw error
    // without bias, and below the raw error.
    EXPECT_LT(std::abs(calibrated - 0.2), 1e-3);
    EXPECT_LT(std::abs(calibrated - 0.2), std::abs(raw - 0.2));
  }
}

TEST(OdometryCalibration, NoDriftEvidenceWithoutDurationOrAcrossAPause) {
  OdometryCalibration c{WithDrift()};
  std::mt19937_64 rng(17);
  const double bias = 0.05 * M_PI / 180.0, scatter = 0.03 * M_PI / 180.0;
  DriveWithDrift(&c, 400, bias, scatter, 2.0 * M_PI / 180.0, &rng);
  const double rate = c.drift_rate();
  // Equal or reversed stamps, and a 10-minute stop whose heading did not drift (a base that
  // detects standstill): none of them moves the rate.
  c.Observe({0.0, 0.25, 0.01}, {}, {0.0, 1e6}, 0.0);
  c.Observe({0.0, 0.25, 0.01}, {}, {0.0, 1e6}, -0.5);
  c.Observe({0.0, 0.0, 0.0}, {}, {0.0, 1e6}, 600.0);
  EXPECT_EQ(c.drift_rate(), rate);
  // A scan estimate that is not a number is no evidence either.
  c.Observe({0.0, 0.25, 0.0}, {}, {std::nan(""), 1e6}, 0.5);
  EXPECT_EQ(c.drift_rate(), rate);
}

TEST(OdometryCalibration, TheDriftFollowsABiasThatChanges) {
  // The cap (min_drift_sigma) keeps the evidence of the last few hundred updates: after the bias
  // flips sign, 1,000 more steps bring the estimate to the new one.
  OdometryCalibration c{WithDrift()};
  std::mt19937_64 rng(9);
  const double bias = 0.05 * M_PI / 180.0, scatter = 0.03 * M_PI / 180.0;
  DriveWithDrift(&c, 1000, bias, scatter, 2.0 * M_PI / 180.0, &rng);
  ASSERT_NEAR(c.drift_rate(), -bias, 3e-4);
  DriveWithDrift(&c, 1000, -bias, scatter, 2.0 * M_PI / 180.0, &rng);
  EXPECT_NEAR(c.drift_rate(), bias, 3e-4);
}

TEST(OdometryCalibration, OffLeavesEverythingAlone) {
  OdometryCalibration c{OdometryCalibrationOptions{}};
  DriveStraight(&c, 100.0, 1.03);
  EXPECT_EQ(c.translation_scale(), 1.0);
  const OdometryDelta u = c.Apply({3.0, 1.0, 3.0});
  EXPECT_EQ(u.rot1, 3.0);
  EXPECT_EQ(u.rot2, 3.0);
}

}  // namespace
}  // namespace testbed::slam
