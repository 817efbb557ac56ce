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
