#include "slam/motion_model.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <vector>

#include "slam/rbpf_options.hpp"

namespace testbed::slam {
namespace {

TEST(MotionModel, DecomposeAndApplyAreInverse) {
  const Pose2 from{1.0, -2.0, 0.4}, to{2.5, -1.0, -0.3};
  const OdometryDelta d = DecomposeMotion(from, to);
  const Pose2 back = ApplyMotion(from, d);
  EXPECT_NEAR(back.x, to.x, 1e-12);
  EXPECT_NEAR(back.y, to.y, 1e-12);
  EXPECT_NEAR(back.theta, to.theta, 1e-12);
}

TEST(MotionModel, BackwardMotionIsAHalfTurnAndBack) {
  const OdometryDelta d = DecomposeMotion({0, 0, 0}, {-0.5, 0.0, 0.0});
  EXPECT_NEAR(d.trans, 0.5, 1e-12);
  EXPECT_NEAR(std::abs(d.rot1), M_PI, 1e-12);
  EXPECT_NEAR(NormalizeAngle(d.rot1 + d.rot2), 0.0, 1e-12);
  const Pose2 back = ApplyMotion({0, 0, 0}, d);
  EXPECT_NEAR(back.x, -0.5, 1e-12);
  EXPECT_NEAR(back.y, 0.0, 1e-12);
}

// Under kMinTransForRot1 the turn counts as rot2 only (the benchmark's convention).
TEST(MotionModel, TinyTranslationPutsTheWholeTurnInRot2) {
  MotionNoise noise;
  const MotionModel model(noise);
  const Eigen::Vector3d s = model.Sigmas({2.0, 0.005, -1.5});
  EXPECT_NEAR(s[0], std::max(noise.rot_from_trans * 0.005, noise.min_sigma_rot), 1e-15);
  EXPECT_NEAR(s[2], noise.rot_from_rot * 0.5 + noise.rot_from_trans * 0.005, 1e-15);
  EXPECT_NEAR(
      s[1],
      std::max(noise.trans_from_trans * 0.005 + noise.trans_from_rot * 0.5, noise.min_sigma_trans),
      1e-15);
}

// Sampled motions, decomposed back into (rot1, trans, rot2), have the mean u and the standard
// deviations of the formulas in MotionNoise. With n samples the sample mean's error has sigma /
// sqrt(n) and the sample standard deviation's error about sigma / sqrt(2 n); the bounds are 5 of
// those.
TEST(MotionModel, SampleMomentsMatchTheNoiseFormulas) {
  MotionNoise noise;
  noise.rot_from_rot = 0.1;
  noise.rot_from_trans = 0.05;
  noise.trans_from_trans = 0.08;
  noise.trans_from_rot = 0.03;
  const MotionModel model(noise);
  const OdometryDelta u{0.3, 1.2, -0.2};
  const double expect_s1 = 0.1 * 0.3 + 0.05 * 1.2;
  const double expect_st = 0.08 * 1.2 + 0.03 * (0.3 + 0.2);
  const double expect_s2 = 0.1 * 0.2 + 0.05 * 1.2;
  const Eigen::Vector3d s = model.Sigmas(u);
  EXPECT_NEAR(s[0], expect_s1, 1e-15);
  EXPECT_NEAR(s[1], expect_st, 1e-15);
  EXPECT_NEAR(s[2], expect_s2, 1e-15);

  RandomStream rng(12345);
  const Pose2 previous{3.0, -1.0, 2.5};
  const int n = 40000;
  double sum[3] = {0, 0, 0}, sum_sq[3] = {0, 0, 0};
  for (int k = 0; k < n; ++k) {
    const OdometryDelta d = DecomposeMotion(previous, model.Sample(previous, u, rng));
    const double e[3] = {d.rot1 - u.rot1, d.trans - u.trans, NormalizeAngle(d.rot2 - u.rot2)};
    for (int j = 0; j < 3; ++j) {
      sum[j] += e[j];
      sum_sq[j] += e[j] * e[j];
    }
  }
  const double sigmas[3] = {expect_s1, expect_st, expect_s2};
  for (int j = 0; j < 3; ++j) {
    const double mean = sum[j] / n;
    const double sd = std::sqrt(sum_sq[j] / n - mean * mean);
    EXPECT_NEAR(mean, 0.0, 5.0 * sigmas[j] / std::sqrt(n)) << "component " << j;
    EXPECT_NEAR(sd, sigmas[j], 5.0 * sigmas[j] / std::sqrt(2.0 * n)) << "component " << j;
  }
}

// Straight motion u = (0, t, 0): by hand, dx = t + n_t, dy = t n_r1, dtheta = n_r1 + n_r2, so the
// covariance is [[st^2 + f^2, 0, 0], [0, t^2 sr^2 + f^2, t sr^2], [0, t sr^2, 2 sr^2]] with f the
// translation floor added to the xy diagonal.
TEST(MotionModel, LikelihoodOfAStraightMotionByHand) {
  MotionNoise noise;
  const MotionModel model(noise);
  const double t = 0.8;
  const OdometryDelta u{0.0, t, 0.0};
  const double sr = noise.rot_from_trans * t, st = noise.trans_from_trans * t;
  const double f2 = noise.min_sigma_trans * noise.min_sigma_trans;
  Eigen::Matrix3d expected;
  expected << st * st + f2, 0, 0, 0, t * t * sr * sr + f2, t * sr * sr, 0, t * sr * sr, 2 * sr * sr;
  const Eigen::Matrix3d cov = model.RelativeCovariance(u);
  EXPECT_LT((cov - expected).cwiseAbs().maxCoeff(), 1e-15);

  const Pose2 previous{1.0, 2.0, M_PI / 2};  // facing +y: forward is world +y
  const double norm = -0.5 * std::log(expected.determinant()) - 1.5 * std::log(2 * M_PI);
  EXPECT_NEAR(model.LogLikelihood(previous, {1.0, 2.0 + t, M_PI / 2}, u), norm, 1e-9);
  // 3 cm too far forward: only the forward (dx in the robot frame) component is off.
  const double e = 0.03;
  EXPECT_NEAR(model.LogLikelihood(previous, {1.0, 2.0 + t + e, M_PI / 2}, u),
              norm - 0.5 * e * e / expected(0, 0), 1e-9);
  // The likelihood peaks at the noise-free prediction.
  EXPECT_GT(model.LogLikelihood(previous, {1.0, 2.0 + t, M_PI / 2}, u),
            model.LogLikelihood(previous, {1.01, 2.0 + t, M_PI / 2 + 0.01}, u));
}

TEST(MotionModel, DefaultNoiseIsTheFiltersDefault) {
  const MotionNoise n;
  const RbpfOptions o;
  EXPECT_EQ(n.rot_from_rot, o.motion.rot_from_rot);
  EXPECT_EQ(n.rot_from_trans, o.motion.rot_from_trans);
  EXPECT_EQ(n.trans_from_trans, o.motion.trans_from_trans);
  EXPECT_EQ(n.trans_from_rot, o.motion.trans_from_rot);
  EXPECT_EQ(n.min_sigma_rot, o.motion.min_sigma_rot);
  EXPECT_EQ(n.min_sigma_trans, o.motion.min_sigma_trans);
}

TEST(MotionModel, StandingStillStillHasAProperDensity) {
  const MotionModel model{MotionNoise{}};
  const double l = model.LogLikelihood({0, 0, 0}, {0.001, -0.001, 0.001}, OdometryDelta{});
  EXPECT_TRUE(std::isfinite(l));
}

}  // namespace
}  // namespace testbed::slam
