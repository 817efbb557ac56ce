#include "slam/loop_correction.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace testbed::slam {
namespace {

std::vector<StampedPose> Straight(int poses, double step) {
  std::vector<StampedPose> path;
  for (int j = 0; j < poses; ++j) path.push_back({j, {j * step, 0.0, 0.0}});
  return path;
}

TEST(PathRelativeCovariance, StraightDrivingAddsTheStepVariances) {
  // Translation noise only (0.1 m/m): each 0.5 m step adds (0.05 m)^2 along x; nothing turns, so
  // nothing leaks into y or theta beyond the model's floors.
  MotionNoise noise;
  noise.rot_from_rot = noise.rot_from_trans = noise.trans_from_rot = 0.0;
  noise.trans_from_trans = 0.1;
  noise.min_sigma_rot = 1e-9;
  noise.min_sigma_trans = 1e-9;
  const MotionModel motion(noise);
  const std::vector<StampedPose> path = Straight(11, 0.5);
  const Eigen::Matrix3d c = PathRelativeCovariance(path, 0, motion);
  EXPECT_NEAR(c(0, 0), 10 * 0.05 * 0.05, 1e-9);
  EXPECT_NEAR(c(1, 1), 0.0, 1e-9);
  EXPECT_NEAR(c(2, 2), 0.0, 1e-9);
  EXPECT_NEAR(PathRelativeCovariance(path, 5, motion)(0, 0), 5 * 0.05 * 0.05, 1e-9);
  EXPECT_EQ(PathRelativeCovariance(path, 10, motion), Eigen::Matrix3d::Zero());
}

TEST(PathRelativeCovariance, HeadingNoiseGrowsTheLateralErrorWithTheLeverArm) {
  // Heading noise only: a heading error picked up early swings every later step sideways, so the
  // lateral variance of a longer path grows faster than linearly (here 4 steps vs 2: > 2x).
  MotionNoise noise;
  noise.rot_from_rot = noise.trans_from_trans = noise.trans_from_rot = 0.0;
  noise.rot_from_trans = 0.05;
  const MotionModel motion(noise);
  const double two = PathRelativeCovariance(Straight(3, 1.0), 0, motion)(1, 1);
  const double four = PathRelativeCovariance(Straight(5, 1.0), 0, motion)(1, 1);
  EXPECT_GT(two, 0.0);
  EXPECT_GT(four, 2.0 * two);
}

}  // namespace
}  // namespace testbed::slam
