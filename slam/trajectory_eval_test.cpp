#include "slam/trajectory_eval.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace testbed::slam {
namespace {

std::vector<StampedPose> Square(int n) {
  std::vector<StampedPose> poses;
  for (int i = 0; i < n; ++i) {
    const double t = 0.1 * i;
    poses.push_back({static_cast<std::int64_t>(i) * 100000000LL,
                     {3.0 * std::cos(t), 2.0 * std::sin(2.0 * t), NormalizeAngle(t + 0.3)}});
  }
  return poses;
}

// The same trajectory seen in another frame: every pose left-multiplied by `frame`.
std::vector<StampedPose> InFrame(const Pose2& frame, const std::vector<StampedPose>& poses) {
  std::vector<StampedPose> out = poses;
  for (auto& p : out) p.pose = Compose(frame, p.pose);
  return out;
}

TEST(TrajectoryEval, AlignmentRecoversARigidMotionExactly) {
  const auto gt = Square(60);
  const Pose2 frame{4.0, -1.5, 2.2};
  const auto est = InFrame(frame, gt);
  PoseAssociation pairs;
  std::string error;
  ASSERT_TRUE(AssociateByIndex(gt, est, &pairs, &error));
  TrajectoryErrors e;
  ASSERT_TRUE(EvaluateTrajectory(gt, est, pairs, &e, &error)) << error;
  const Pose2 expected = Inverse(frame);
  EXPECT_NEAR(e.alignment.x, expected.x, 1e-9);
  EXPECT_NEAR(e.alignment.y, expected.y, 1e-9);
  EXPECT_NEAR(e.alignment.theta, expected.theta, 1e-12);
  EXPECT_LT(e.ate_rmse_m, 1e-9);
  EXPECT_LT(e.ate_rot_rmse_deg, 1e-9);
  EXPECT_LT(e.rel_trans_mean_m, 1e-9);
  EXPECT_LT(e.rel_rot_mean_deg, 1e-9);
}

TEST(TrajectoryEval, AteOfAKnownPerturbation) {
  // Estimate = ground truth shifted by +d and -d in x on alternate poses (mean zero, so the optimal
  // alignment is close to identity and the RMSE is d); checked against the direct formula instead.
  const auto gt = Square(50);
  auto est = gt;
  const double d = 0.2;
  for (std::size_t i = 0; i < est.size(); ++i) est[i].pose.x += (i % 2 ? d : -d);
  PoseAssociation pairs;
  std::string error;
  ASSERT_TRUE(AssociateByIndex(gt, est, &pairs, &error));
  TrajectoryErrors e;
  ASSERT_TRUE(EvaluateTrajectory(gt, est, pairs, &e, &error));
  // Alignment can only lower the error below the unaligned RMSE d.
  EXPECT_LE(e.ate_rmse_m, d + 1e-12);
  // Any other rigid motion scores worse than the optimum: probe a few.
  for (const Pose2 probe : {Pose2{0.01, 0, 0}, Pose2{0, -0.01, 0}, Pose2{0, 0, 0.01}}) {
    const Pose2 t = Compose(probe, e.alignment);
    double ss = 0;
    for (std::size_t i = 0; i < gt.size(); ++i) {
      const Pose2 a = Compose(t, est[i].pose);
      ss += std::pow(a.x - gt[i].pose.x, 2) + std::pow(a.y - gt[i].pose.y, 2);
    }
    EXPECT_GT(std::sqrt(ss / gt.size()), e.ate_rmse_m);
  }
  // Relative error: each step's translation error is exactly 2d in x of the world, rotated into
  // the pose's frame: |E_t| = 2d for every step, so mean 2d and std 0.
  EXPECT_NEAR(e.rel_trans_mean_m, 2 * d, 1e-12);
  EXPECT_NEAR(e.rel_trans_std_m, 0.0, 1e-9);
  EXPECT_NEAR(e.rel_rot_mean_deg, 0.0, 1e-12);
}

// An estimate whose every position is the truth's scaled by 0.9 about the start (the same
// headings), then seen in another frame: every step is 10 % short along the direction of travel,
// whatever the frame (the figure uses each step's own relative motion, not the alignment).
TEST(TrajectoryEval, AlongTrackScaleErrorIsTheStepsShortfall) {
  const auto gt = Square(21);
  auto scaled = gt;
  for (auto& p : scaled) p.pose = {0.9 * p.pose.x, 0.9 * p.pose.y, p.pose.theta};
  const auto est = InFrame({1.5, -2.0, 0.7}, scaled);
  PoseAssociation pairs;
  std::string error;
  ASSERT_TRUE(AssociateByStamp(gt, est, 0, &pairs, &error)) << error;
  TrajectoryErrors e;
  ASSERT_TRUE(EvaluateTrajectory(gt, est, pairs, &e, &error)) << error;
  EXPECT_NEAR(e.along_track_scale_error, -0.1, 1e-12);
  ASSERT_TRUE(EvaluateTrajectory(gt, gt, pairs, &e, &error)) << error;
  EXPECT_NEAR(e.along_track_scale_error, 0.0, 1e-12);
}

TEST(TrajectoryEval, RelativeRotationErrorMeanAndStd) {
  // Heading errors 0, +a, 0, +a, ... on alternate poses: step errors alternate +a and -a, |.| = a.
  const auto gt = Square(21);
  auto est = gt;
  const double a = 0.01;
  for (std::size_t i = 1; i < est.size(); i += 2) est[i].pose.theta += a;
  PoseAssociation pairs;
  std::string error;
  ASSERT_TRUE(AssociateByIndex(gt, est, &pairs, &error));
  TrajectoryErrors e;
  ASSERT_TRUE(EvaluateTrajectory(gt, est, pairs, &e, &error));
  EXPECT_NEAR(e.rel_rot_mean_deg, a * 180 / M_PI, 1e-9);
  EXPECT_NEAR(e.rel_rot_std_deg, 0.0, 1e-9);
}

TEST(TrajectoryEval, AssociationByStampSkipsUnmatchedAndPicksNearest) {
  const auto gt = Square(10);                                        // stamps 0, 0.1 s, ... 0.9 s
  std::vector<StampedPose> est = {{gt[3].stamp_ns + 1000, {}},       // near pose 3
                                  {gt[7].stamp_ns - 2000, {}},       // near pose 7
                                  {gt[9].stamp_ns + 50000000, {}}};  // 50 ms after the last: none
  PoseAssociation pairs;
  std::string error;
  ASSERT_TRUE(AssociateByStamp(gt, est, 1000000, &pairs, &error));
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_EQ(pairs[0], std::make_pair(std::size_t{3}, std::size_t{0}));
  EXPECT_EQ(pairs[1], std::make_pair(std::size_t{7}, std::size_t{1}));
  est = {{-5000000000LL, {}}};
  EXPECT_FALSE(AssociateByStamp(gt, est, 1000000, &pairs, &error));
  EXPECT_FALSE(AssociateByIndex(gt, est, &pairs, &error));
  EXPECT_NE(error.find("1 vs 10"), std::string::npos) << error;
}

TEST(TrajectoryEval, TooFewPairsIsAnError) {
  const auto gt = Square(1);
  PoseAssociation pairs = {{0, 0}};
  TrajectoryErrors e;
  std::string error;
  EXPECT_FALSE(EvaluateTrajectory(gt, gt, pairs, &e, &error));
}

}  // namespace
}  // namespace testbed::slam
