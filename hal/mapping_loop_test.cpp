// The mapping loop's contract on a scripted scan source: it maps to the end of the stream, stops at
// the duration or when asked, keeps the odometry and ground truth of the processed scans (dropping
// ground truth that does not cover them all), and reports a source error with what it mapped so
// far.
#include "hal/mapping_loop.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace testbed::hal {
namespace {

// Scans of a round room of radius 3 m seen from a robot driving along x, 0.1 m a scan, 10 Hz.
class ScriptedSource : public ScanSource {
 public:
  ScriptedSource(int scans, int fail_at, bool truth_everywhere)
      : scans_(scans), fail_at_(fail_at), truth_everywhere_(truth_everywhere) {}
  ReadStatus Next(slam::LaserScan* scan, slam::OdometryReading* odometry) override {
    if (next_ == fail_at_) return ReadStatus::kError;
    if (next_ >= scans_) return ReadStatus::kEndOfStream;
    const double x = 0.1 * next_;
    scan->stamp_ns = next_ * 100000000LL;
    scan->angle_min = -0.5;
    scan->angle_increment = 1.0 / 59;
    scan->range_min = 0.1;
    scan->range_max = 10.0;
    scan->ranges.resize(60);
    for (int i = 0; i < 60; ++i) {
      // Distance from (x, 0) along bearing a to the circle of radius 3 m.
      const double a = scan->angle_min + i * scan->angle_increment;
      const double b = x * std::cos(a);
      scan->ranges[i] = static_cast<float>(-b + std::sqrt(b * b - (x * x - 9.0)));
    }
    *odometry = {scan->stamp_ns, {x, 0.0, 0.0}};
    ++next_;
    return ReadStatus::kOk;
  }
  std::string LastError() const override { return "scripted failure"; }
  bool GroundTruthAt(std::int64_t stamp_ns, slam::Pose2* pose) const override {
    if (!truth_everywhere_ && stamp_ns == 300000000LL) return false;
    *pose = {stamp_ns * 1e-9, 0.0, 0.0};
    return true;
  }

 private:
  int scans_, fail_at_;
  bool truth_everywhere_;
  int next_ = 0;
};

slam::RbpfOptions Options() {
  slam::RbpfOptions o;
  o.particles = 4;
  o.update_every_scan = true;
  return o;
}

TEST(MappingLoop, MapsToTheEndWithOdometryAndGroundTruth) {
  ScriptedSource source(8, -1, true);
  MappingResult r;
  std::string error;
  ASSERT_TRUE(RunMapping(&source, Options(), MappingOptions{}, nullptr, &r, &error)) << error;
  EXPECT_EQ(r.scans_read, 8);
  EXPECT_EQ(r.scans_processed, 8);
  ASSERT_EQ(r.trajectory.size(), 8u);
  ASSERT_EQ(r.odometry.size(), 8u);
  ASSERT_EQ(r.ground_truth.size(), 8u);
  EXPECT_NEAR(r.odometry[3].pose.x, 0.3, 1e-12);
  EXPECT_EQ(r.ground_truth[5].stamp_ns, r.trajectory[5].stamp_ns);
  EXPECT_EQ(r.update_ms.size(), 8u);
  EXPECT_NEAR(r.sensor_seconds, 0.7, 1e-12);
  EXPECT_FALSE(r.stopped);
  EXPECT_GT(r.map.width, 0);
}

TEST(MappingLoop, StopsAtTheDurationOrWhenAsked) {
  MappingResult r;
  std::string error;
  {
    ScriptedSource source(20, -1, true);
    MappingOptions o;
    o.duration_s = 0.45;  // scans at 0, 0.1, ..., 0.4 s
    ASSERT_TRUE(RunMapping(&source, Options(), o, nullptr, &r, &error)) << error;
    EXPECT_EQ(r.scans_read, 5);
    EXPECT_TRUE(r.stopped);
  }
  {
    ScriptedSource source(20, -1, true);
    int asked = 0;
    ASSERT_TRUE(RunMapping(
        &source, Options(), MappingOptions{}, [&] { return ++asked > 3; }, &r, &error));
    EXPECT_EQ(r.scans_read, 3);
    EXPECT_TRUE(r.stopped);
  }
}

TEST(MappingLoop, PartialGroundTruthIsDroppedAndErrorsKeepTheResult) {
  MappingResult r;
  std::string error;
  ScriptedSource gaps(6, -1, false);  // no true pose at 0.3 s
  ASSERT_TRUE(RunMapping(&gaps, Options(), MappingOptions{}, nullptr, &r, &error));
  EXPECT_TRUE(r.ground_truth.empty());
  EXPECT_EQ(r.trajectory.size(), 6u);
  ScriptedSource failing(10, 4, true);
  EXPECT_FALSE(RunMapping(&failing, Options(), MappingOptions{}, nullptr, &r, &error));
  EXPECT_EQ(error, "scripted failure");
  EXPECT_EQ(r.scans_read, 4);
  EXPECT_EQ(r.trajectory.size(), 4u);  // what was mapped before the error
}

}  // namespace
}  // namespace testbed::hal
