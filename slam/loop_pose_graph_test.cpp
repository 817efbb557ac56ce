// OptimiseLoopPath (eq. (L8)) on hand-built paths of 1 m steps.
#include "slam/loop_pose_graph.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace testbed::slam {
namespace {

// A path of `poses` 1 m steps, each turning by `turn` (rad) after it: an arc when turn != 0.
std::vector<StampedPose> Arc(int poses, double turn) {
  std::vector<StampedPose> path{{0, {0.0, 0.0, 0.0}}};
  for (int j = 1; j < poses; ++j) path.push_back({j, Compose(path.back().pose, {1.0, 0.0, turn})});
  return path;
}

MotionModel Noise() {
  MotionNoise n;
  n.rot_from_rot = 0.05;
  n.rot_from_trans = 0.02;
  n.trans_from_trans = 0.05;
  n.trans_from_rot = 0.05;
  return MotionModel(n);
}

const Eigen::Matrix3d kTightLoop = Eigen::Vector3d(1e-6, 1e-6, 1e-8).asDiagonal();

// A loop that agrees with the path changes nothing.
TEST(OptimiseLoopPath, AConsistentLoopLeavesThePath) {
  const std::vector<StampedPose> path = Arc(8, 0.1);
  const std::vector<StampedPose> out =
      OptimiseLoopPath(path, 2, Between(path[2].pose, path.back().pose), kTightLoop, Noise());
  for (std::size_t j = 0; j < path.size(); ++j) {
    EXPECT_NEAR(out[j].pose.x, path[j].pose.x, 1e-9);
    EXPECT_NEAR(out[j].pose.y, path[j].pose.y, 1e-9);
    EXPECT_NEAR(out[j].pose.theta, path[j].pose.theta, 1e-9);
  }
}

// The robot drove straight along x, but the path turned 0.01 rad after every step (a gyro
// drifting): the last of 11 poses is 0.45 m to the left and 0.1 rad off. A loop from the first
// pose that puts the last one back on the line, at (10, 0, 0), bends the whole arc back: every
// step loses about the same turn (equal step covariances). The motion model correlates a step's
// sideways error with its turn (both come from rot1), so the optimum is not exactly the line:
// here within 5 mm and 7 mrad of it (asserted: 1 cm, 0.01 rad), against 0.45 m for the input.
// Spreading by path length, the earlier correction, rotates pose 5 by 0.05 rad about the first
// pose and leaves it 0.125 m off the line.
TEST(OptimiseLoopPath, AHeadingDriftIsBentBack) {
  const std::vector<StampedPose> path = Arc(11, 0.01);
  ASSERT_GT(path.back().pose.y, 0.4);
  const std::vector<StampedPose> out =
      OptimiseLoopPath(path, 0, {10.0, 0.0, 0.0}, kTightLoop, Noise());
  ASSERT_EQ(out.size(), path.size());
  for (int j = 0; j <= 10; ++j) {
    EXPECT_NEAR(out[j].pose.x, j, 0.01) << j;
    EXPECT_NEAR(out[j].pose.y, 0.0, 0.01) << j;
    EXPECT_NEAR(out[j].pose.theta, 0.0, 0.01) << j;
    EXPECT_EQ(out[j].stamp_ns, j);
  }
  EXPECT_NEAR(out[10].pose.x, 10.0, 1e-3);
  EXPECT_NEAR(out[10].pose.y, 0.0, 1e-3);
}

// Poses up to `from` stay exactly; the last lands on the (tight) loop.
TEST(OptimiseLoopPath, PosesBeforeTheLoopStayAndTheLastLandsOnIt) {
  const std::vector<StampedPose> path = Arc(11, 0.0);
  const Pose2 relative{5.5, 0.8, 0.2};  // from pose 4 (at x = 4)
  const std::vector<StampedPose> out = OptimiseLoopPath(path, 4, relative, kTightLoop, Noise());
  for (int j = 0; j <= 4; ++j) {
    EXPECT_EQ(out[j].pose.x, path[j].pose.x);
    EXPECT_EQ(out[j].pose.y, path[j].pose.y);
    EXPECT_EQ(out[j].pose.theta, path[j].pose.theta);
  }
  const Pose2 got = Between(out[4].pose, out[10].pose);
  EXPECT_NEAR(got.x, relative.x, 1e-2);
  EXPECT_NEAR(got.y, relative.y, 1e-2);
  EXPECT_NEAR(got.theta, relative.theta, 1e-3);
}

}  // namespace
}  // namespace testbed::slam
