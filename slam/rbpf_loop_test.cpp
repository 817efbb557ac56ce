#include <gtest/gtest.h>

#include <cmath>

#include "slam/loop_observation.hpp"
#include "slam/rbpf.hpp"
#include "slam/synthetic_room.hpp"

namespace testbed::slam {
namespace {

TEST(LoopMahalanobisSq, HandChecked) {
  const Eigen::Matrix3d info = 100.0 * Eigen::Matrix3d::Identity();  // sigma 0.1 everywhere
  // Predicted relative pose (1, 0, 0); observed 0.1 m to the left: one sigma, d^2 = 1.
  EXPECT_NEAR(LoopMahalanobisSq({0, 0, 0}, {1, 0, 0}, {1, 0.1, 0}, info), 1.0, 1e-12);
  // The relative pose is taken in the first pose's frame: from (1, 1, 90 deg) to (1, 2, 90 deg)
  // is one metre straight ahead.
  EXPECT_NEAR(LoopMahalanobisSq({1, 1, M_PI / 2}, {1, 2, M_PI / 2}, {1, 0, 0}, info), 0.0, 1e-12);
  // Headings wrap: predicted pi - 0.05, observed -pi + 0.05 differ by 0.1 rad, not 2 pi - 0.1.
  EXPECT_NEAR(LoopMahalanobisSq({0, 0, 0}, {0, 0, M_PI - 0.05}, {0, 0, -M_PI + 0.05}, info), 1.0,
              1e-9);
}

// A filter that ran a synthetic loop, its best path, and a loop observation built from that path
// between the first scan and the last.
struct Ran {
  explicit Ran(bool loop_closure = true) {
    RbpfOptions o;
    o.loop.enabled = loop_closure;
    o.particles = 20;
    o.update.every_scan = true;
    slam = std::make_unique<RbpfSlam>(o, 5, 1);
    const SyntheticRun run = MakeSyntheticRun(30, 9);
    for (std::size_t k = 0; k < run.scans.size(); ++k) slam->AddScan(run.scans[k], run.odometry[k]);
    path = slam->BestTrajectory();
    z.from_stamp_ns = path.front().stamp_ns;
    z.to_stamp_ns = path.back().stamp_ns;
    z.relative = Between(path.front().pose, path.back().pose);
    z.covariance = Eigen::Matrix3d::Identity() * 1e-6;  // 1 mm, 1 mrad
  }
  std::unique_ptr<RbpfSlam> slam;
  std::vector<StampedPose> path;
  LoopObservation z;
};

TEST(AddLoopObservation, ALoopOnlyTheBestPathExplainsSelectsIt) {
  Ran r;
  const double before = r.slam->EffectiveSampleSize();
  ASSERT_GT(before, 2.0);  // the particles differ, or the test says nothing
  const LoopOutcome out = r.slam->AddLoopObservation(r.z);
  EXPECT_EQ(out.status, LoopOutcome::Status::kAccepted);
  EXPECT_EQ(out.min_mahalanobis_sq, 0.0);
  EXPECT_GE(out.consistent_particles, 1);
  EXPECT_EQ(out.n_eff_before, before);
  // The other particles lie millimetres, i.e. many sigmas, away: each keeps exp(-gate / 2) = 3e-4
  // of its weight, so N_eff falls to about 1 + 19 * 3e-4 and the filter resamples.
  EXPECT_LT(out.n_eff_after, 1.1);
  EXPECT_TRUE(out.resampled);
  const std::vector<StampedPose> after = r.slam->BestTrajectory();
  EXPECT_EQ(after.back().pose.x, r.path.back().pose.x);
  EXPECT_EQ(after.back().pose.y, r.path.back().pose.y);
}

// A loop to a place that looks the same 5 m away (a repeated door, an identical table set): no
// particle explains it, nor does the motion model over the short path. Nothing changes.
TEST(AddLoopObservation, ALoopToARepeatedPlaceFarAwayChangesNothing) {
  Ran r;
  r.z.relative.x += 5.0;  // 5 m off, sigma 5 cm: d^2 = 10^4 for every particle
  r.z.covariance = Eigen::Matrix3d::Identity() * 0.0025;
  const double before = r.slam->EffectiveSampleSize();
  const LoopOutcome out = r.slam->AddLoopObservation(r.z);
  // Nor could the motion model over a path of 30 short steps explain 5 m.
  EXPECT_EQ(out.status, LoopOutcome::Status::kImplausible);
  EXPECT_GT(out.min_mahalanobis_sq, 16.27);
  EXPECT_GT(out.path_mahalanobis_sq, 16.27);
  EXPECT_EQ(out.consistent_particles, 0);
  EXPECT_EQ(r.slam->EffectiveSampleSize(), before);
  EXPECT_FALSE(out.resampled);
  EXPECT_EQ(r.slam->BestTrajectory().back().pose.x, r.path.back().pose.x);
}

TEST(AddLoopObservation, TwoAgreeingLoopsNoParticleExplainsCorrectThePath) {
  // 0.3 m off the best path at 1 cm: every particle is far beyond the gate, but the motion model
  // over 30 steps allows it. The first loop waits; a second one a scan later, putting the robot
  // where the first did (carried along the path), corrects the best path and restarts the filter
  // from it.
  const SyntheticRun run = MakeSyntheticRun(31, 9);
  RbpfOptions o;
  o.loop.enabled = true;
  o.particles = 20;
  o.update.every_scan = true;
  RbpfSlam slam(o, 5, 1);
  for (std::size_t k = 0; k + 1 < run.scans.size(); ++k)
    slam.AddScan(run.scans[k], run.odometry[k]);
  const std::vector<StampedPose> path = slam.BestTrajectory();
  LoopObservation z;
  z.from_stamp_ns = path.front().stamp_ns;
  z.to_stamp_ns = path.back().stamp_ns;
  z.relative = Between(path.front().pose, path.back().pose);
  z.relative.y += 0.3;
  z.covariance = Eigen::Matrix3d::Identity() * 1e-4;
  const Pose2 target = Compose(path.front().pose, z.relative);
  const LoopOutcome first = slam.AddLoopObservation(z);
  EXPECT_EQ(first.status, LoopOutcome::Status::kPending);
  EXPECT_LE(first.path_mahalanobis_sq, 16.27);
  EXPECT_EQ(slam.BestTrajectory().back().pose.y, path.back().pose.y);  // nothing changed yet

  slam.AddScan(run.scans.back(), run.odometry.back());
  const std::vector<StampedPose> later = slam.BestTrajectory();
  z.to_stamp_ns = later.back().stamp_ns;
  const Pose2 target_now = Compose(target, Between(path.back().pose, later.back().pose));
  z.relative = Between(later.front().pose, target_now);
  const LoopOutcome second = slam.AddLoopObservation(z);
  EXPECT_EQ(second.status, LoopOutcome::Status::kCorrected);
  EXPECT_TRUE(second.resampled);
  EXPECT_EQ(slam.EffectiveSampleSize(), 20.0);
  const std::vector<StampedPose> corrected = slam.BestTrajectory();
  ASSERT_EQ(corrected.size(), later.size());
  EXPECT_EQ(corrected.front().pose.x, later.front().pose.x);  // the loop's start stays
  // Eq. (L8) weighs the loop (1 cm sigma) against the stretch's 30 steps, whose motion-model
  // covariance is far wider: the last pose lands within one loop sigma of the target.
  EXPECT_NEAR(corrected.back().pose.x, target_now.x, 0.01);
  EXPECT_NEAR(corrected.back().pose.y, target_now.y, 0.01);
  EXPECT_NEAR(slam.Estimate().x, corrected.back().pose.x, 1e-9);  // every particle restarted there
  // And the filter goes on from the corrected pose (one more loop now agrees).
  const LoopOutcome third = slam.AddLoopObservation(z);
  EXPECT_EQ(third.status, LoopOutcome::Status::kAccepted);
}

TEST(AddLoopObservation, RefusesUnknownScansAndBadCovariances) {
  Ran r;
  LoopObservation stale = r.z;
  stale.to_stamp_ns = r.path[r.path.size() - 2].stamp_ns;  // not the last processed scan
  EXPECT_EQ(r.slam->AddLoopObservation(stale).status, LoopOutcome::Status::kUnknownScan);
  LoopObservation nowhere = r.z;
  nowhere.from_stamp_ns = r.path.front().stamp_ns - 1;  // no processed scan has this stamp
  EXPECT_EQ(r.slam->AddLoopObservation(nowhere).status, LoopOutcome::Status::kUnknownScan);
  LoopObservation singular = r.z;
  singular.covariance.setZero();
  EXPECT_EQ(r.slam->AddLoopObservation(singular).status, LoopOutcome::Status::kBadCovariance);
  LoopObservation nan = r.z;
  nan.relative.theta = std::nan("");
  EXPECT_EQ(r.slam->AddLoopObservation(nan).status, LoopOutcome::Status::kBadCovariance);
}

TEST(AddLoopObservation, OffIgnoresEveryLoop) {
  Ran r(false);
  const double before = r.slam->EffectiveSampleSize();
  EXPECT_EQ(r.slam->AddLoopObservation(r.z).status, LoopOutcome::Status::kDisabled);
  EXPECT_EQ(r.slam->EffectiveSampleSize(), before);
}

TEST(AddLoopObservation, BeforeTheFirstScanNothingIsKnown) {
  RbpfOptions o;
  o.loop.enabled = true;
  RbpfSlam slam(o, 1, 1);
  LoopObservation z;
  EXPECT_EQ(slam.AddLoopObservation(z).status, LoopOutcome::Status::kUnknownScan);
}

}  // namespace
}  // namespace testbed::slam
