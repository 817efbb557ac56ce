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

TEST(DistributeLoopCorrection, ASidewaysErrorIsSpreadByPathLength) {
  // The last of 11 poses along x (10 m) belongs 1 m to the left: pose j moves j / 10 m.
  const std::vector<StampedPose> path = Straight(11, 1.0);
  const std::vector<StampedPose> out = DistributeLoopCorrection(path, 0, {10.0, 1.0, 0.0});
  ASSERT_EQ(out.size(), path.size());
  for (int j = 0; j <= 10; ++j) {
    EXPECT_NEAR(out[j].pose.x, j, 1e-12);
    EXPECT_NEAR(out[j].pose.y, 0.1 * j, 1e-12);
    EXPECT_NEAR(out[j].pose.theta, 0.0, 1e-12);
    EXPECT_EQ(out[j].stamp_ns, j);
  }
}

TEST(DistributeLoopCorrection, PosesBeforeTheLoopStayAndTheLastIsTheTarget) {
  const std::vector<StampedPose> path = Straight(11, 1.0);
  const Pose2 target{9.5, 0.8, 0.2};
  const std::vector<StampedPose> out = DistributeLoopCorrection(path, 4, target);
  for (int j = 0; j <= 4; ++j) EXPECT_EQ(out[j].pose.x, path[j].pose.x);
  EXPECT_EQ(out[10].pose.x, target.x);
  EXPECT_EQ(out[10].pose.y, target.y);
  EXPECT_EQ(out[10].pose.theta, target.theta);
  // Halfway along the corrected stretch, half the turn.
  EXPECT_NEAR(out[7].pose.theta, 0.1, 1e-12);
}

}  // namespace
}  // namespace testbed::slam
