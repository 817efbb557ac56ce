// The odometry calibration in the filter (RbpfOptions::calibration, slam/odometry_calibration.hpp),
// with the depth camera's 58-degree, 4 m, 160-beam scan and the depth-camera profile, at every
// scan:
// - in SyntheticRoom::Default(), whose walls, boxes and pillar fix the pose in every direction,
//   with odometry that reads every distance 1 % long and every turn 1 % short (MakeSyntheticRun,
//   the real-log benchmark's corruption): the scales it learns move from 1 towards the truth;
// - along a corridor with no feature, whose length the scan cannot see: the scale stays at 1,
//   whatever the filter's own steps were (they are the prediction there, and a fit to them would
//   follow its own output).
#include <gtest/gtest.h>

#include <cmath>

#include "slam/rbpf.hpp"
#include "slam/rbpf_profiles.hpp"
#include "slam/synthetic_room.hpp"

namespace testbed::slam {
namespace {

RbpfOptions DepthCameraEveryScan() {
  RbpfOptions o;
  EXPECT_TRUE(RbpfProfile("depth-camera", &o));
  EXPECT_TRUE(o.calibration.enabled);
  o.particles = 10;
  o.loop.enabled = false;
  o.update.linear = o.update.angular = 0.0;
  return o;
}

// The odometry reads distance 1 % long and turns 1 % short: the truth is 0.990 and 1.010. Over
// 400 steps (about 40 m and three turns) the estimate moves part of the way, pulled by its prior
// (sigma 2 %) and by a scan whose information is tempered. Measured, seeds 1-4: translation
// 0.9942 / 0.9995 / 0.9941 / 0.9975 (mean 0.9963), rotation 0.9991 / 1.0006 / 1.0052 / 1.0062
// (mean 1.0028). Asserted: each translation scale between the truth and 1 (with 0.001 either
// side), the means on the truth's side of 1.
TEST(RbpfCalibration, LearnsTheScalesWhereTheScanFixesThePose) {
  double translation = 0.0, rotation = 0.0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    SCOPED_TRACE(seed);
    const SyntheticRun run = MakeSyntheticRun(400, seed, 160, 58.0 * M_PI / 180.0, 4.0);
    RbpfSlam slam(DepthCameraEveryScan(), seed, 1);
    for (std::size_t k = 0; k < run.scans.size(); ++k) slam.AddScan(run.scans[k], run.odometry[k]);
    const UpdateReport& r = slam.LastUpdate();
    EXPECT_GT(r.translation_scale, 0.989);
    EXPECT_LT(r.translation_scale, 1.001);
    translation += r.translation_scale / 4.0;
    rotation += r.rotation_scale / 4.0;
  }
  EXPECT_LT(translation, 0.999);
  EXPECT_GT(rotation, 1.0);
}

// 38 m along walls 2 m apart with nothing on them, the wheels reading 1 % short. The scan cannot
// see the distance; what it seems to see, at the end of its range where the last scans' walls
// end, is a pull back along them. Measured, seeds 1-4: 1.0005 / 1.0005 / 1.0003 / 1.0005 from the
// returns nearer than 2.5 m (the profile's); from every return, 0.9904 / 0.9899 / 0.9891 / 0.9904
// (`calibration_established_travel` 0), which made the path 1.6 % short where the odometry is 1 %.
TEST(RbpfCalibration, AFeaturelessCorridorTeachesNothing) {
  const SyntheticRoom corridor({{-2.0, -1.0, 60.0, -1.0}, {-2.0, 1.0, 60.0, 1.0}});
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    SCOPED_TRACE(seed);
    RbpfSlam slam(DepthCameraEveryScan(), seed, 1);
    for (int k = 0; k <= 150; ++k) {
      const Pose2 truth{k * 0.2537, 0.0, 0.0};
      const std::int64_t stamp = k * 100'000'000LL;
      const LaserScan scan = corridor.Scan(truth, 160, 58.0 * M_PI / 180.0, 4.0, stamp);
      slam.AddScan(scan, {stamp, {0.99 * truth.x, 0.0, 0.0}});
    }
    EXPECT_NEAR(slam.LastUpdate().translation_scale, 1.0, 0.001);
    EXPECT_EQ(slam.LastUpdate().rotation_scale, 1.0);  // no turn
  }
}

}  // namespace
}  // namespace testbed::slam
