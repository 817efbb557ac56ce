// PeerScanLog: what a peer filter reads back from scans.clf is the scan ours processed, its
// odometry and its sensor mount; beams without information become no-returns.
#include "tools/testbed/peer_scan_log.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <sstream>

namespace testbed::cli {
namespace {

TEST(PeerScanLog, ReadsBackAsTheProcessedScansWithTheirOdometry) {
  constexpr float kInf = std::numeric_limits<float>::infinity();
  hal::ScanReading reading;
  slam::LaserScan& scan = reading.scan;
  scan.stamp_ns = 2'500'000'000;
  scan.angle_min = -0.5;
  scan.angle_increment = 0.25;
  scan.range_min = 0.45;
  scan.range_max = 4.0;
  scan.sensor_pose = {0.1, 0.0, 0.0};
  scan.ranges = {1.5f, std::numeric_limits<float>::quiet_NaN(), -kInf, kInf, 3.25f};
  reading.odometry = {scan.stamp_ns, {2.0, -1.0, 0.3}};
  PeerScanLog log;
  log.Add(reading);
  reading.scan.stamp_ns = reading.odometry.stamp_ns = 2'600'000'000;
  reading.odometry.pose.x = 2.25;
  log.Add(reading);
  std::string text, error;
  ASSERT_TRUE(log.Format(&text, &error)) << error;
  std::istringstream in(text);
  const hal::CarmenLog back = hal::ParseCarmenLog(in, "scans.clf");
  ASSERT_EQ(back.scans.size(), 2u);
  EXPECT_TRUE(back.warnings.empty());
  const slam::LaserScan& s = back.scans[1];
  EXPECT_EQ(s.stamp_ns, 2'600'000'000);
  EXPECT_NEAR(s.angle_min, -0.5, 1e-6);
  EXPECT_NEAR(s.angle_increment, 0.25, 1e-6);
  EXPECT_NEAR(s.sensor_pose.x, 0.1, 1e-6);
  ASSERT_EQ(s.ranges.size(), 5u);
  EXPECT_FLOAT_EQ(s.ranges[0], 1.5f);
  EXPECT_EQ(s.ranges[1], kInf);  // NaN (no information): a no-return, CARMEN has no other code
  EXPECT_EQ(s.ranges[2], kInf);  // -inf (nearer than range_min): the same
  EXPECT_EQ(s.ranges[3], kInf);  // a no-return
  EXPECT_FLOAT_EQ(s.ranges[4], 3.25f);
  EXPECT_NEAR(back.scan_odometry[1].pose.x, 2.25, 1e-6);
  EXPECT_NEAR(back.scan_odometry[1].pose.theta, 0.3, 1e-6);
}

}  // namespace
}  // namespace testbed::cli
