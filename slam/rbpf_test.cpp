#include "slam/rbpf.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "slam/synthetic_room.hpp"

namespace testbed::slam {
namespace {

RbpfOptions EveryScan(int particles) {
  RbpfOptions o;
  o.particles = particles;
  o.update.every_scan = true;
  return o;
}

std::vector<StampedPose> RunFilter(const SyntheticRun& run, const RbpfOptions& o,
                                   std::uint64_t seed, int threads) {
  RbpfSlam slam(o, seed, threads);
  for (std::size_t k = 0; k < run.scans.size(); ++k) slam.AddScan(run.scans[k], run.odometry[k]);
  return slam.BestTrajectory();
}

double RmsError(const std::vector<Pose2>& truth, const std::vector<Pose2>& estimate) {
  double sum = 0.0;
  for (std::size_t k = 0; k < truth.size(); ++k) {
    sum += std::pow(truth[k].x - estimate[k].x, 2) + std::pow(truth[k].y - estimate[k].y, 2);
  }
  return std::sqrt(sum / static_cast<double>(truth.size()));
}

// The same seed gives the same trajectory bit for bit on 1, 2 and 4 threads.
TEST(RbpfSlam, BitIdenticalWhateverTheThreadCount) {
  const SyntheticRun run = MakeSyntheticRun(60, 5);
  const RbpfOptions o = EveryScan(12);
  const std::vector<StampedPose> one = RunFilter(run, o, 77, 1);
  ASSERT_EQ(one.size(), run.scans.size());
  for (int threads : {2, 4}) {
    const std::vector<StampedPose> many = RunFilter(run, o, 77, threads);
    ASSERT_EQ(many.size(), one.size());
    for (std::size_t k = 0; k < one.size(); ++k) {
      EXPECT_EQ(many[k].stamp_ns, one[k].stamp_ns);
      EXPECT_EQ(many[k].pose.x, one[k].pose.x) << "threads " << threads << " scan " << k;
      EXPECT_EQ(many[k].pose.y, one[k].pose.y) << "threads " << threads << " scan " << k;
      EXPECT_EQ(many[k].pose.theta, one[k].pose.theta) << "threads " << threads << " scan " << k;
    }
  }
  // A different seed draws different numbers (the streams really depend on it).
  const std::vector<StampedPose> other = RunFilter(run, o, 78, 1);
  bool differs = false;
  for (std::size_t k = 0; k < one.size(); ++k) differs |= other[k].pose.x != one[k].pose.x;
  EXPECT_TRUE(differs);
}

// On a 30 m loop with the benchmark's odometry corruption the filter stays far closer to the truth
// than the odometry: the scan matching and the proposal work end to end. The map frame is the
// odometry frame at the first scan, which is the true first pose here, so no alignment is needed.
TEST(RbpfSlam, BeatsOdometryOnASyntheticLoop) {
  const SyntheticRun run = MakeSyntheticRun(300, 11);
  RbpfSlam slam(EveryScan(10), 3, 2);
  for (std::size_t k = 0; k < run.scans.size(); ++k) {
    ASSERT_TRUE(slam.AddScan(run.scans[k], run.odometry[k]));
  }
  std::vector<Pose2> est, odom;
  for (const StampedPose& p : slam.BestTrajectory()) est.push_back(p.pose);
  for (const OdometryReading& r : run.odometry) odom.push_back(r.pose);
  const double filter = RmsError(run.truth, est), odometry = RmsError(run.truth, odom);
  EXPECT_LT(filter, 0.25 * odometry) << "filter " << filter << " m, odometry " << odometry << " m";
  // Half a cell: the map's own discretisation is the floor of what the matcher can resolve.
  EXPECT_LT(filter, 0.05) << "filter " << filter << " m";
  EXPECT_EQ(slam.ProcessedScans(), static_cast<int>(run.scans.size()));
  const ProbabilityGrid map = slam.BestMap();
  // The room is 12 m x 8 m; the map covers it (plus the odd beam through nothing) at 5 cm.
  EXPECT_GE(map.width * map.resolution, 11.0);
  EXPECT_GE(map.height * map.resolution, 7.0);
  const Pose2 e = slam.Estimate();
  EXPECT_NEAR(e.x, run.truth.back().x, 0.1);
  EXPECT_NEAR(e.y, run.truth.back().y, 0.1);
}

TEST(RbpfSlam, SkipsScansUntilTheRobotHasMovedEnough) {
  const SyntheticRun run = MakeSyntheticRun(50, 2);  // 5 m in 0.1 m steps
  RbpfOptions o;
  o.particles = 4;
  o.update.linear = 1.0;
  o.update.angular = 10.0;
  RbpfSlam slam(o, 1, 1);
  int updated = 0;
  for (std::size_t k = 0; k < run.scans.size(); ++k)
    updated += slam.AddScan(run.scans[k], run.odometry[k]);
  // The first scan, then one about every 10 scans (odometry steps are about 0.101 m).
  EXPECT_GE(updated, 5);
  EXPECT_LE(updated, 6);
  EXPECT_EQ(slam.ProcessedScans(), updated);
  EXPECT_EQ(static_cast<int>(slam.BestTrajectory().size()), updated);
}

// A corrupt odometry jump (1e9 m, or NaN) is refused with a message naming the pose and the bound,
// before any cell coordinate is computed; the filter is unchanged and takes the next good scan.
TEST(RbpfSlam, RefusesOdometryBeyondTheMapExtent) {
  const SyntheticRun run = MakeSyntheticRun(3, 2);
  RbpfSlam slam(EveryScan(4), 1, 1);
  ASSERT_TRUE(slam.AddScan(run.scans[0], run.odometry[0]));
  OdometryReading jump = run.odometry[1];
  jump.pose.x += 1e9;
  try {
    slam.AddScan(run.scans[1], jump);
    ADD_FAILURE() << "no exception";
  } catch (const std::out_of_range& e) {
    EXPECT_NE(std::string(e.what()).find("max_map_extent 1000 m"), std::string::npos) << e.what();
  }
  OdometryReading nan = run.odometry[1];
  nan.pose.y = std::nan("");
  EXPECT_THROW(slam.AddScan(run.scans[1], nan), std::out_of_range);
  EXPECT_EQ(slam.ProcessedScans(), 1);
  EXPECT_TRUE(slam.AddScan(run.scans[1], run.odometry[1]));
  EXPECT_EQ(slam.ProcessedScans(), 2);
  RbpfOptions bad = EveryScan(4);
  bad.scan.max_usable_range = bad.scan.max_range + 1.0;  // issue 13 finding 5: was accepted
  EXPECT_NE(RbpfOptionsError(bad).find("max_usable_range must be <= max_range"), std::string::npos);
  bad = EveryScan(4);
  bad.max_map_extent = 0.0;
  EXPECT_THROW(RbpfSlam(bad, 1, 1), std::invalid_argument);
  bad = EveryScan(1000000);  // 7.7 GB before failing, as issue 13 measured
  EXPECT_NE(RbpfOptionsError(bad).find("particles must be in [1, 10000]"), std::string::npos);
  bad = EveryScan(4);
  bad.map.resolution = 1e-300;  // TiledGrid::Grow spun forever
  EXPECT_NE(RbpfOptionsError(bad).find("resolution must be in [0.001, 10]"), std::string::npos);
  bad = EveryScan(4);
  bad.max_map_extent = 0.0;
  EXPECT_THROW(RbpfSlam(bad, 1, 1), std::invalid_argument);
}

TEST(RbpfSlam, RejectsImpossibleOptions) {
  RbpfOptions o;
  o.particles = 0;
  EXPECT_THROW(RbpfSlam(o, 1, 1), std::invalid_argument);
  o = RbpfOptions{};
  o.proposal.samples = 8;
  EXPECT_THROW(RbpfSlam(o, 1, 1), std::invalid_argument);
  EXPECT_EQ(RbpfOptionsError(RbpfOptions{}), "");
  EXPECT_THROW(RbpfSlam(RbpfOptions{}, 1, 0), std::invalid_argument);
  // Scoring across the surface needs the surfaces' normals, and not the free-cell check.
  o = RbpfOptions{};
  o.match.along_weight = 0.0;
  EXPECT_EQ(RbpfOptionsError(o),
            "match_along_weight below 1 needs normals: normal_radius must be > 0");
  o.scan.normal_radius = 0.3;
  EXPECT_EQ(RbpfOptionsError(o), "");
  o.match.front_check = true;
  EXPECT_NE(RbpfOptionsError(o).find("cannot be combined"), std::string::npos);
  o.match.front_check = false;
  o.match.along_weight = 1.5;
  EXPECT_EQ(RbpfOptionsError(o), "match_along_weight must be in [0, 1], got 1.5");
}

}  // namespace
}  // namespace testbed::slam
