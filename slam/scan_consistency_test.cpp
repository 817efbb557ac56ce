// Scan consistency on exact synthetic scans: the true trajectory gives the matcher's own error, a
// trajectory with a known heading error gives that error (within a bound derived from the first),
// and a corridor, which fixes no position along itself, is left out.
#include "slam/scan_consistency.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "slam/synthetic_room.hpp"

namespace testbed::slam {
namespace {

TEST(ScanConsistency, RanksATrajectoryWithAKnownHeadingErrorBelowTheTruth) {
  const SyntheticRun run = MakeSyntheticRun(60, 1, 361);
  // Every odd pose turned by 0.01 rad about itself: each consecutive pair's relative heading is off
  // by exactly 0.01 rad, one way or the other, its translation by under a millimetre.
  std::vector<Pose2> noisy = run.truth;
  for (std::size_t k = 1; k < noisy.size(); k += 2) noisy[k].theta += 0.01;
  const ScanConsistency c = MeasureScanConsistency(run.scans, {run.truth, noisy});
  EXPECT_EQ(c.pairs_tried, 60);
  EXPECT_GE(c.pairs_used, 50) << "the room fixes every pose";
  // The truth's figure is the matcher's own error on exact scans (measured 4.1 mm, 0.082 degrees):
  // bounded at a fifth of a cell and a tenth of a degree.
  EXPECT_LT(c.rms_trans_m[0], 0.01);
  EXPECT_LT(c.rms_rot_deg[0], 0.1);
  // noisy - match = (noisy - truth) + (truth - match) pair by pair, so by Minkowski's inequality
  // the RMS of the first is within the truth's RMS of the known error's, 0.01 rad.
  const double known_deg = 0.01 * 180.0 / M_PI;
  EXPECT_NEAR(c.rms_rot_deg[1], known_deg, c.rms_rot_deg[0] + 1e-9);
  EXPECT_GT(c.rms_rot_deg[1], 3.0 * c.rms_rot_deg[0]);
}

TEST(ScanConsistency, LeavesOutPairsWhoseMatchTheScansDoNotFix) {
  // Two parallel walls 2 m apart, far longer than the range: nothing fixes x along them.
  const SyntheticRoom corridor({{-100, -1, 100, -1}, {-100, 1, 100, 1}});
  std::vector<LaserScan> scans;
  std::vector<Pose2> poses;
  for (int k = 0; k < 5; ++k) {
    poses.push_back({0.1 * k, 0.0, 0.0});
    scans.push_back(corridor.Scan(poses.back(), 181, M_PI, 10.0, k));
  }
  const ScanConsistency c = MeasureScanConsistency(scans, {poses});
  EXPECT_EQ(c.pairs_tried, 4);
  EXPECT_EQ(c.pairs_used, 0);
}

TEST(ScanConsistency, RejectsATrajectoryOfTheWrongSize) {
  const SyntheticRun run = MakeSyntheticRun(5, 1);
  std::vector<Pose2> short_path(run.truth.begin(), run.truth.end() - 1);
  EXPECT_THROW(MeasureScanConsistency(run.scans, {short_path}), std::invalid_argument);
  ScanConsistencyOptions bad;
  bad.gap = 0;
  EXPECT_THROW(MeasureScanConsistency(run.scans, {run.truth}, bad), std::invalid_argument);
}

}  // namespace
}  // namespace testbed::slam
