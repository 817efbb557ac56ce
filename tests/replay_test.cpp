// The RBPF SLAM on a committed slice of a real log (tests/data/intel-300, see
// tests/data/README.md): the first 300 scans of the Intel Research Lab log with corrupted odometry.
// A regression in the filter (motion model, matching, proposal, weights, resampling, map) shows up
// as a larger ATE.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "hal/carmen_log.hpp"
#include "hal/trajectory_io.hpp"
#include "slam/rbpf.hpp"
#include "slam/trajectory_eval.hpp"

namespace testbed {
namespace {

std::string DataDir() {
  // CTest sets TESTBED_SOURCE_DIR; the compiled-in default serves a binary run by hand.
  const char* root = std::getenv("TESTBED_SOURCE_DIR");
  return std::string(root ? root : TESTBED_SOURCE_DIR_DEFAULT) + "/tests/data/intel-300";
}

double Ate(const std::vector<slam::StampedPose>& gt, const std::vector<slam::StampedPose>& est) {
  slam::PoseAssociation pairs;
  slam::TrajectoryErrors errors;
  std::string error;
  EXPECT_TRUE(slam::AssociateByStamp(gt, est, 1000000, &pairs, &error)) << error;
  EXPECT_EQ(pairs.size(), est.size());
  EXPECT_TRUE(slam::EvaluateTrajectory(gt, est, pairs, &errors, &error)) << error;
  return errors.ate_rmse_m;
}

TEST(ReplaySlice, RbpfBeatsOdometryByFarOnTheIntelSlice) {
  hal::CarmenLog log;
  std::vector<slam::StampedPose> gt, odom;
  std::string error;
  ASSERT_TRUE(hal::ReadCarmenLog(DataDir() + "/log", &log, &error)) << error;
  ASSERT_TRUE(hal::ReadTrajectory(DataDir() + "/groundtruth.txt", &gt, &error)) << error;
  ASSERT_TRUE(hal::ReadTrajectory(DataDir() + "/odometry.txt", &odom, &error)) << error;
  ASSERT_TRUE(log.warnings.empty()) << log.warnings.front();
  ASSERT_EQ(log.scans.size(), 300u);

  slam::RbpfOptions options;  // the library's defaults, every scan, as the benchmark runs it
  options.update.every_scan = true;
  slam::RbpfSlam slam(options, /*seed=*/1, /*threads=*/2);
  for (std::size_t i = 0; i < log.scans.size(); ++i)
    slam.AddScan(log.scans[i], log.scan_odometry[i]);
  const std::vector<slam::StampedPose> trajectory = slam.BestTrajectory();
  ASSERT_EQ(trajectory.size(), log.scans.size());

  const double odom_ate = Ate(gt, odom);
  const double slam_ate = Ate(gt, trajectory);
  RecordProperty("odometry_ate_m", std::to_string(odom_ate));
  RecordProperty("slam_ate_m", std::to_string(slam_ate));
  // Measured (see tests/data/README.md): odometry alone 4.26 m on this slice (fixed data: exact).
  EXPECT_NEAR(odom_ate, 4.26, 0.01);
  // Measured with the defaults (`testbed replay --every-scan --seed S` + `testbed eval`): seeds 1-5
  // scored 0.048, 0.082, 0.095, 0.051, 0.064 m. Regressions measured the same way (seed 1): one
  // particle 0.200 m, no scan matching (min_score=1e9) 0.226 m, 0.2 m cells 0.943 m; the bound,
  // ~1.6x the worst seed, catches them. A milder one stays under it: the earlier obstacle threshold
  // (occupied_log_odds=0) 0.140 m. The run is deterministic for a seed, so only a change of the
  // filter's results moves this figure.
  constexpr double kMaxAteM = 0.15;
  EXPECT_LT(slam_ate, kMaxAteM) << "odometry alone: " << odom_ate << " m";
}

}  // namespace
}  // namespace testbed
