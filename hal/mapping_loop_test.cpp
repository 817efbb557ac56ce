// The mapping loop's contract on a scripted scan source: it maps to the end of the stream, stops at
// the duration or when asked, keeps the odometry and ground truth of the processed scans (dropping
// ground truth that does not cover them all), and reports a source error with what it mapped so
// far. DeviceScanSource's own tests are in device_scan_source_test.cpp.
#include "hal/mapping_loop.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <limits>
#include <mutex>
#include <thread>
#include <vector>

namespace testbed::hal {
namespace {

// Scans of a round room of radius 3 m seen from a robot driving along x, 0.1 m a scan, 10 Hz.
class ScriptedSource : public ScanSource {
 public:
  ScriptedSource(int scans, int fail_at, bool truth_everywhere)
      : scans_(scans), fail_at_(fail_at), truth_everywhere_(truth_everywhere) {}
  ReadStatus Next(ScanReading* reading) override {
    if (next_ == fail_at_) return ReadStatus::kError;
    if (next_ >= scans_) return ReadStatus::kEndOfStream;
    const double x = 0.1 * next_;
    slam::LaserScan* scan = &reading->scan;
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
    reading->odometry = {scan->stamp_ns, {x, 0.0, 0.0}};
    reading->ground_truth.reset();
    if (truth_everywhere_ || scan->stamp_ns != 300000000LL)
      reading->ground_truth = slam::Pose2{scan->stamp_ns * 1e-9, 0.0, 0.0};
    ++next_;
    return ReadStatus::kOk;
  }
  std::string LastError() const override { return "scripted failure"; }

 private:
  int scans_, fail_at_;
  bool truth_everywhere_;
  int next_ = 0;
};

slam::RbpfOptions Options() {
  slam::RbpfOptions o;
  o.particles = 4;
  o.update.every_scan = true;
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

// ScriptedSource with the stamp (or the odometry) of one scan replaced.
class AlteredSource : public ScanSource {
 public:
  AlteredSource(int scans, int index, std::int64_t stamp_ns, double odometry_x = 0.0)
      : inner_(scans, -1, true), index_(index), stamp_ns_(stamp_ns), odometry_x_(odometry_x) {}
  ReadStatus Next(ScanReading* reading) override {
    const ReadStatus s = inner_.Next(reading);
    if (s == ReadStatus::kOk && read_++ == index_) {
      if (stamp_ns_ >= 0) reading->scan.stamp_ns = reading->odometry.stamp_ns = stamp_ns_;
      if (odometry_x_ != 0.0) reading->odometry.pose.x = odometry_x_;
    }
    return s;
  }
  std::string LastError() const override { return inner_.LastError(); }

 private:
  ScriptedSource inner_;
  int index_;
  std::int64_t stamp_ns_;
  double odometry_x_;
  int read_ = 0;
};

TEST(MappingLoop, ImplausibleStampsStopTheRunOrAreDropped) {
  MappingResult r;
  std::string error;
  // Scan 4 (index 3) stamped 0.1 s, before scan 3's 0.2 s: a clock running backwards.
  AlteredSource backwards(8, 3, 100000000LL);
  EXPECT_FALSE(RunMapping(&backwards, Options(), MappingOptions{}, nullptr, &r, &error));
  EXPECT_NE(error.find("scan 4: stamp 0.100000 s is not after the previous scan's 0.200000 s"),
            std::string::npos)
      << error;
  EXPECT_EQ(r.trajectory.size(), 3u);  // the three scans before it are kept
  // Dropped instead: 7 of the 8 scans mapped, one counted.
  MappingOptions drop;
  drop.bad_stamps = MappingOptions::BadStamps::kDrop;
  AlteredSource again(8, 3, 100000000LL);
  ASSERT_TRUE(RunMapping(&again, Options(), drop, nullptr, &r, &error)) << error;
  EXPECT_EQ(r.stamps_dropped, 1);
  EXPECT_EQ(r.scans_read, 7);
  // A stamp 1e6 s ahead: beyond max_stamp_gap_s (300 s), not 10 of 50 scans under a duration.
  AlteredSource jump(8, 3, 1'000'000'000'000'000LL);
  EXPECT_FALSE(RunMapping(&jump, Options(), MappingOptions{}, nullptr, &r, &error));
  EXPECT_NE(error.find("is more than 300.000000 s after the previous scan's"), std::string::npos)
      << error;
}

// Kept instead (a CARMEN log's stamps are the logger's): all 8 scans mapped, one counted, and the
// sensor time is the sum of the plausible steps: 0.1 + 0.1, nothing for the step back to 0.1 s,
// then 0.3 (0.1 -> 0.4) + 0.1 + 0.1 + 0.1.
TEST(MappingLoop, ImplausibleStampsCanBeKeptInTheStreamsOrder) {
  MappingOptions keep;
  keep.bad_stamps = MappingOptions::BadStamps::kKeep;
  AlteredSource backwards(8, 3, 100000000LL);  // 0.0 0.1 0.2 [0.1] 0.4 0.5 0.6 0.7
  MappingResult r;
  std::string error;
  ASSERT_TRUE(RunMapping(&backwards, Options(), keep, nullptr, &r, &error)) << error;
  EXPECT_EQ(r.scans_read, 8);
  EXPECT_EQ(r.stamps_out_of_order, 1);
  EXPECT_EQ(r.stamps_dropped, 0);
  EXPECT_EQ(r.trajectory.size(), 8u);
  EXPECT_NEAR(r.sensor_seconds, 0.2 + 0.3 + 0.1 + 0.1 + 0.1, 1e-12);
}

// Blocks its caller in Block() until Release(): a device read (in a source's Next) or an update
// (in the progress callback, which RunMapping calls while it holds the filter) that hangs.
class Hang {
 public:
  void Block() {
    std::unique_lock<std::mutex> lock(mutex_);
    blocked_ = true;
    changed_.notify_all();
    changed_.wait(lock, [this] { return released_; });
  }
  void WaitUntilBlocked() {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [this] { return blocked_; });
  }
  void Release() {
    std::lock_guard<std::mutex> lock(mutex_);
    released_ = true;
    changed_.notify_all();
  }

 private:
  std::mutex mutex_;
  std::condition_variable changed_;
  bool blocked_ = false, released_ = false;
};

// ScriptedSource whose Next hangs before scan `block_at` (0-based).
class BlockingSource : public ScanSource {
 public:
  BlockingSource(int scans, int block_at, Hang* hang)
      : inner_(scans, -1, true), block_at_(block_at), hang_(hang) {}
  ReadStatus Next(ScanReading* reading) override {
    if (read_++ == block_at_) hang_->Block();
    return inner_.Next(reading);
  }
  std::string LastError() const override { return inner_.LastError(); }

 private:
  ScriptedSource inner_;
  int block_at_, read_ = 0;
  Hang* hang_;
};

// While the source hangs, another thread reads the run exactly as far as it got (not a stale
// snapshot: the interval is an hour), and the run then goes on to the end undisturbed.
TEST(MappingLoop, AnotherThreadReadsWhatWasMappedWhileTheSourceHangs) {
  Hang hang;
  BlockingSource source(8, 5, &hang);
  LiveMapping live(3600.0);
  MappingOptions options;
  options.live = &live;
  MappingResult partial, r;
  bool from_snapshot = true;
  EXPECT_FALSE(live.Read(std::chrono::milliseconds(0), &partial, &from_snapshot));
  std::string error;
  bool ok = false;
  std::thread run([&] { ok = RunMapping(&source, Options(), options, nullptr, &r, &error); });
  hang.WaitUntilBlocked();
  ASSERT_TRUE(live.Read(std::chrono::seconds(10), &partial, &from_snapshot));
  EXPECT_FALSE(from_snapshot);
  EXPECT_EQ(partial.scans_read, 5);
  EXPECT_EQ(partial.trajectory.size(), 5u);
  EXPECT_EQ(partial.odometry.size(), 5u);
  EXPECT_EQ(partial.ground_truth.size(), 5u);
  EXPECT_GT(partial.map.width, 0);
  hang.Release();
  run.join();
  ASSERT_TRUE(ok) << error;
  EXPECT_EQ(r.trajectory.size(), 8u);
  // The same first five poses: reading did not disturb the filter.
  ScriptedSource plain(8, -1, true);
  MappingResult alone;
  ASSERT_TRUE(RunMapping(&plain, Options(), MappingOptions{}, nullptr, &alone, &error));
  for (int i = 0; i < 8; ++i) EXPECT_EQ(r.trajectory[i].pose.x, alone.trajectory[i].pose.x);
  // After the run only the snapshot (taken at the first update) is left to read.
  ASSERT_TRUE(live.Read(std::chrono::milliseconds(0), &partial, &from_snapshot));
  EXPECT_TRUE(from_snapshot);
  EXPECT_EQ(partial.scans_read, 1);
}

// While an update hangs (holding the filter), a reader gets the snapshot: with an interval of 0 s
// the one after the last update that ended.
TEST(MappingLoop, AnotherThreadReadsTheLastSnapshotWhileAnUpdateHangs) {
  Hang hang;
  ScriptedSource source(8, -1, true);
  LiveMapping live(0.0);
  MappingOptions options;
  options.live = &live;
  options.progress = [&hang](long read, int, double) {
    if (read == 6) hang.Block();  // after scan 6's update and snapshot, holding the filter
  };
  MappingResult partial, r;
  bool from_snapshot = false;
  std::string error;
  std::thread run([&] { RunMapping(&source, Options(), options, nullptr, &r, &error); });
  hang.WaitUntilBlocked();
  ASSERT_TRUE(live.Read(std::chrono::milliseconds(50), &partial, &from_snapshot));
  EXPECT_TRUE(from_snapshot);
  EXPECT_EQ(partial.scans_read, 6);
  EXPECT_EQ(partial.trajectory.size(), 6u);
  EXPECT_GT(partial.map.width, 0);
  hang.Release();
  run.join();
  EXPECT_EQ(r.trajectory.size(), 8u);
}

TEST(MappingLoop, AFilterExceptionKeepsWhatWasMappedBefore) {
  // Odometry 1e6 m away at scan 5 (index 4): beyond max_map_extent, AddScan throws.
  AlteredSource far(8, 4, -1, 1e6);
  MappingResult r;
  std::string error;
  EXPECT_FALSE(RunMapping(&far, Options(), MappingOptions{}, nullptr, &r, &error));
  EXPECT_NE(error.find("SLAM failed at scan 5"), std::string::npos) << error;
  EXPECT_EQ(r.trajectory.size(), 4u);
  EXPECT_GT(r.map.width, 0);
}

}  // namespace
}  // namespace testbed::hal
