// DeviceScanSource on scripted devices: it asks for the images of only the frames the filter uses,
// the filter then processes the same frames (or, where the motion jumps, the frame after) as with
// every image, and keyframes come with their color on processed scans.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "hal/mapping_loop.hpp"

namespace testbed::hal {
namespace {

// A 30 Hz depth camera facing a wall 2 m away; counts the reads with and without image.
class WallCamera : public DepthCamera {
 public:
  WallCamera(int frames, bool two_phase) : frames_(frames), two_phase_(two_phase) {}
  CameraIntrinsics Intrinsics() const override {
    CameraIntrinsics k;
    k.width = 32;
    k.height = 24;
    k.fx = k.fy = 30.0;
    k.cx = 15.5;
    k.cy = 11.5;
    return k;
  }
  ReadStatus Read(DepthFrame* depth, ColorFrame* color) override {
    if (next_ >= frames_) return ReadStatus::kEndOfStream;
    stamp_ = StampOf(next_++);
    held_ = !depth;
    if (!depth) {
      ++imageless_;
      return ReadStatus::kOk;
    }
    Images(depth, color);
    return ReadStatus::kOk;
  }
  std::int64_t LastStampNs() const override { return two_phase_ ? stamp_ : -1; }
  bool CanRetrieve() const override { return two_phase_; }
  ReadStatus Retrieve(DepthFrame* depth, ColorFrame* color) override {
    if (!two_phase_ || !held_ || !depth) return ReadStatus::kError;
    held_ = false;
    ++retrieved_;
    Images(depth, color);
    return ReadStatus::kOk;
  }
  std::string LastError() const override { return {}; }
  static std::int64_t StampOf(int frame) { return (frame * 1000000000LL + 15) / 30; }
  int images_ = 0, imageless_ = 0, colors_ = 0, retrieved_ = 0;

 private:
  void Images(DepthFrame* depth, ColorFrame* color) {
    ++images_;
    depth->stamp_ns = stamp_;
    depth->intrinsics = Intrinsics();
    depth->depth_m.assign(32 * 24, 2.0f);
    if (color) {
      ++colors_;
      *color = {stamp_, 32, 24, std::vector<std::uint8_t>(32 * 24 * 3, 7)};
    }
  }

  int frames_;
  bool two_phase_;
  int next_ = 0;
  std::int64_t stamp_ = -1;
  bool held_ = false;  // the last frame was read without images
};

// 50 Hz wheel encoders of a base that stands, drives at 0.5 m/s, turns on the spot at 1 rad/s and
// then drives with a speed that jumps between 0.2 and 1.6 m/s every 0.3 s (a threshold of the
// update policy is then crossed by a step no extrapolation from the last frames foresees).
class ScriptedBase : public Base {
 public:
  explicit ScriptedBase(const WheelGeometry& w) {
    const double dt = 1e-4;
    double left = 0.0, right = 0.0;  // m travelled by each wheel
    for (int k = 0; k * 0.02 <= 8.0; ++k) {
      const std::int64_t stamp = k * 20000000LL;
      const auto ticks = [&](double metres) {
        const double t =
            std::llround(metres / (2 * M_PI * w.wheel_radius) * w.ticks_per_revolution);
        return static_cast<std::uint16_t>(static_cast<std::int64_t>(t) & 0xffff);
      };
      samples_.push_back({stamp, ticks(left), ticks(right)});
      for (double t = k * 0.02; t < (k + 1) * 0.02 - dt / 2; t += dt) {
        double v = 0.0, omega = 0.0;
        if (t >= 1.0 && t < 3.0) v = 0.5;
        if (t >= 3.0 && t < 5.0) omega = 1.0;
        if (t >= 5.0) v = static_cast<int>((t - 5.0) / 0.3) % 2 ? 1.6 : 0.2;
        left += (v - omega * w.track_width / 2) * dt;
        right += (v + omega * w.track_width / 2) * dt;
      }
    }
  }
  ReadStatus ReadEncoders(std::int64_t until_ns, std::vector<WheelEncoderSample>* out) override {
    while (next_ < samples_.size() && samples_[next_].stamp_ns <= until_ns)
      out->push_back(samples_[next_++]);
    return ReadStatus::kOk;
  }
  void SetVelocity(const VelocityCommand&) override {}
  std::string LastError() const override { return {}; }

 private:
  std::vector<WheelEncoderSample> samples_;
  std::size_t next_ = 0;
};

struct GatedRun {
  MappingResult result;
  int images = 0, imageless = 0, retrieved = 0;
  DeviceScanSource::Stats stats;
};

GatedRun MapWall(bool two_phase, const slam::RbpfOptions& slam_options) {
  RobotGeometry geometry;
  WallCamera camera(240, two_phase);  // 8 s
  ScriptedBase base(geometry.wheels);
  DeviceScanSource source(&camera, &base, nullptr, geometry, DepthToScanOptions{},
                          OdometryOptions{}, slam::RbpfSlam::GateFor(slam_options));
  GatedRun run;
  std::string error;
  EXPECT_TRUE(RunMapping(&source, slam_options, MappingOptions{}, nullptr, &run.result, &error))
      << error;
  run.images = camera.images_;
  run.imageless = camera.imageless_;
  run.retrieved = camera.retrieved_;
  run.stats = source.stats();
  return run;
}

slam::RbpfOptions DistanceOptions() {
  slam::RbpfOptions o;
  o.particles = 4;
  o.update.linear = 0.3;
  o.update.angular = 0.4;
  return o;
}

TEST(MappingLoop, ReadsTheImagesOfOnlyTheFramesTheFilterUses) {
  const GatedRun all = MapWall(false, DistanceOptions());  // one phase: every image is read
  const GatedRun gated = MapWall(true, DistanceOptions());
  EXPECT_EQ(all.images, 240);
  EXPECT_EQ(all.imageless, 0);
  EXPECT_EQ(all.result.images_skipped, 0);
  EXPECT_EQ(gated.images + gated.imageless - gated.retrieved, 240);
  EXPECT_EQ(gated.result.images_skipped, gated.imageless - gated.retrieved);
  // Images only of the frames the filter used: one per update.
  EXPECT_EQ(gated.images, gated.result.scans_processed);
  EXPECT_EQ(gated.retrieved, gated.images);
  // The same updates at the same frames with the same results, speed jumps included (2 m driven at
  // 0.3 m an update and 2 rad turned at 0.4 rad an update before them).
  ASSERT_GT(all.result.odometry.size(), 12u);
  ASSERT_EQ(all.result.trajectory.size(), gated.result.trajectory.size());
  for (std::size_t k = 0; k < all.result.trajectory.size(); ++k) {
    const slam::StampedPose& a = all.result.trajectory[k];
    const slam::StampedPose& g = gated.result.trajectory[k];
    ASSERT_EQ(a.stamp_ns, g.stamp_ns) << k;
    EXPECT_EQ(a.pose.x, g.pose.x) << k;
    EXPECT_EQ(a.pose.y, g.pose.y) << k;
    EXPECT_EQ(a.pose.theta, g.pose.theta) << k;
  }
  EXPECT_EQ(all.result.odometry.back().stamp_ns, gated.result.odometry.back().stamp_ns);
  EXPECT_GT(all.result.odometry.back().stamp_ns, 7000000000LL);  // updates in the speed jumps
}

TEST(MappingLoop, EveryImageIsReadWhenTheFilterUsesEveryScan) {
  slam::RbpfOptions o = DistanceOptions();
  o.update.every_scan = true;
  const GatedRun run = MapWall(true, o);
  EXPECT_EQ(run.images, 240);
  EXPECT_EQ(run.result.images_skipped, 0);
  EXPECT_EQ(run.result.scans_processed, 240 - run.stats.frames_without_odometry);
}

// Keyframes every 1 m or 1 rad: handed out with the frame's depth and color on readings the filter
// processes (so the filter's path holds their stamps), at least that far apart.
TEST(MappingLoop, KeyframesComeWithColorOnProcessedScansEverySoFar) {
  const slam::RbpfOptions o = DistanceOptions();
  RobotGeometry geometry;
  WallCamera camera(240, true);
  ScriptedBase base(geometry.wheels);
  DeviceScanSource source(&camera, &base, nullptr, geometry, DepthToScanOptions{},
                          OdometryOptions{}, slam::RbpfSlam::GateFor(o));
  source.RequestKeyframes(1.0, 1.0);
  std::vector<slam::Pose2> keyframe_odometry;
  MappingOptions options;
  options.on_keyframe = [&](const ScanReading& r, slam::RbpfSlam* slam) {
    ASSERT_TRUE(r.keyframe_depth && r.keyframe_color);
    EXPECT_EQ(r.keyframe_color->stamp_ns, r.scan.stamp_ns);
    EXPECT_EQ(r.keyframe_depth->depth_m.size(), 32u * 24u);
    EXPECT_EQ(slam->BestTrajectory().back().stamp_ns, r.scan.stamp_ns);  // processed
    keyframe_odometry.push_back(r.odometry.pose);
  };
  MappingResult result;
  std::string error;
  ASSERT_TRUE(RunMapping(&source, o, options, nullptr, &result, &error)) << error;
  // 0.5 m/s for 2 s, 2 rad on the spot, then 3 s at 0.2-1.6 m/s (about 2.7 m): about 1 + 1 + 2 + 2.
  ASSERT_GE(keyframe_odometry.size(), 4u);
  EXPECT_LE(keyframe_odometry.size(), 8u);
  for (std::size_t k = 1; k < keyframe_odometry.size(); ++k) {
    const slam::Pose2 d = slam::Between(keyframe_odometry[k - 1], keyframe_odometry[k]);
    EXPECT_TRUE(std::hypot(d.x, d.y) >= 1.0 || std::abs(d.theta) >= 1.0) << "keyframe " << k;
  }
  EXPECT_EQ(source.stats().keyframes, static_cast<std::int64_t>(keyframe_odometry.size()));
  // Color is retrieved with the images of the frames the filter uses: the keyframes' only.
  EXPECT_EQ(camera.colors_, static_cast<int>(keyframe_odometry.size()));
}

}  // namespace
}  // namespace testbed::hal
