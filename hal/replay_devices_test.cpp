// Record -> replay through the HAL devices: frames, colors, encoder and gyro samples and ground
// truth come back exactly as recorded and in the live reading order; the scan source over the
// replayed devices produces the scans and odometry of the recorded streams.
#include "hal/replay_devices.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>

namespace testbed::hal {
namespace {

constexpr std::int64_t kMs = 1000000;

struct Sample {
  std::vector<DepthFrame> frames;
  std::vector<ColorFrame> colors;
  std::vector<WheelEncoderSample> encoders;
  std::vector<GyroSample> gyros;
  std::vector<slam::StampedPose> truth;
};

RecordingHeader Header() {
  RecordingHeader h;
  h.robot_name = "replay test";
  h.geometry.wheels = {0.05, 0.3, 1000};
  h.geometry.camera.z = 0.3;
  h.intrinsics = {32, 24, 28.5, 28.5, 15.5, 11.5};
  h.has_ground_truth = true;
  return h;
}

// 10 frames at 30 Hz (a wall 1.5 m ahead, whole millimetres so they read back exactly), encoders at
// 50 Hz driving straight at 0.2 m/s, gyro at 100 Hz, ground truth at the frames; color every 3rd
// frame. Written as `testbed record` writes: the samples up to a frame's stamp, the frame, its
// color.
Sample WriteRecording(const std::string& path, int color_every = 3) {
  const RecordingHeader h = Header();
  std::string error;
  auto w = RecordingWriter::Create(path, h, &error);
  EXPECT_TRUE(w) << error;
  Sample s;
  std::int64_t enc_t = 0, gyro_t = 0;
  for (int i = 0; i < 10; ++i) {
    const std::int64_t t = 100 * kMs + i * 33333333LL;
    for (; enc_t <= t; enc_t += 20 * kMs) {
      const auto ticks =
          static_cast<std::uint16_t>(enc_t / kMs * 0.2 / 1000.0 / (2 * M_PI * 0.05) * 1000);
      s.encoders.push_back({enc_t, ticks, ticks});
      EXPECT_TRUE(w->WriteEncoders(s.encoders.back()));
    }
    for (; gyro_t <= t; gyro_t += 10 * kMs) {
      s.gyros.push_back({gyro_t, 0.0, true, 0.0});
      EXPECT_TRUE(w->WriteGyro(s.gyros.back()));
    }
    s.truth.push_back({t, {0.2 * t * 1e-9, 0.0, 0.0}});
    EXPECT_TRUE(w->WriteGroundTruth(s.truth.back()));
    DepthFrame f{t, h.intrinsics, std::vector<float>(32 * 24, 1.5f)};
    f.depth_m[i] = 0.0f;
    s.frames.push_back(f);
    EXPECT_TRUE(w->WriteDepth(f));
    if (i % color_every == 0) {
      s.colors.push_back(
          {t, 32, 24, std::vector<std::uint8_t>(32 * 24 * 3, static_cast<std::uint8_t>(i))});
      EXPECT_TRUE(w->WriteColor(s.colors.back()));
    }
  }
  EXPECT_TRUE(w->Finish()) << w->error();
  return s;
}

std::string TempPath(const std::string& name) {
  return testing::TempDir() + "/hal_replay_" + std::to_string(getpid()) + "_" + name;
}

TEST(RecordingReplay, DevicesGiveBackTheRecordedStreamsFrameForFrame) {
  const std::string path = TempPath("devices.tbrec");
  const Sample s = WriteRecording(path);
  std::string error;
  auto replay = RecordingReplay::Open(path, &error);
  ASSERT_TRUE(replay) << error;
  EXPECT_EQ(replay->header().robot_name, "replay test");
  EXPECT_EQ(replay->camera().Intrinsics().fx, 28.5);
  std::vector<WheelEncoderSample> encoders;
  std::vector<GyroSample> gyros;
  DepthFrame depth;
  ColorFrame color;
  std::size_t colors = 0;
  for (std::size_t i = 0; i < s.frames.size(); ++i) {
    ASSERT_EQ(replay->camera().Read(&depth, &color), ReadStatus::kOk)
        << replay->camera().LastError();
    EXPECT_EQ(depth.stamp_ns, s.frames[i].stamp_ns);
    EXPECT_EQ(depth.depth_m, s.frames[i].depth_m);
    if (i % 3 == 0) {
      EXPECT_EQ(color.stamp_ns, s.colors[colors].stamp_ns);
      EXPECT_EQ(color.rgb, s.colors[colors].rgb);
      ++colors;
    } else {
      EXPECT_TRUE(color.rgb.empty());
    }
    const std::size_t enc_before = encoders.size(), gyro_before = gyros.size();
    EXPECT_EQ(replay->gyro().Read(depth.stamp_ns, &gyros), ReadStatus::kOk);
    EXPECT_EQ(replay->base().ReadEncoders(depth.stamp_ns, &encoders), ReadStatus::kOk);
    EXPECT_GT(encoders.size(), enc_before);
    EXPECT_GT(gyros.size(), gyro_before);
    EXPECT_LE(encoders.back().stamp_ns, depth.stamp_ns);
    slam::Pose2 truth;
    ASSERT_TRUE(replay->GroundTruthAt(depth.stamp_ns, &truth));
    EXPECT_EQ(truth.x, s.truth[i].pose.x);
  }
  EXPECT_EQ(replay->camera().Read(&depth, nullptr), ReadStatus::kEndOfStream);
  ASSERT_EQ(encoders.size(), s.encoders.size());
  for (std::size_t i = 0; i < encoders.size(); ++i) {
    EXPECT_EQ(encoders[i].stamp_ns, s.encoders[i].stamp_ns);
    EXPECT_EQ(encoders[i].left_ticks, s.encoders[i].left_ticks);
  }
  EXPECT_EQ(gyros.size(), s.gyros.size());
  EXPECT_EQ(replay->base().ReadEncoders(INT64_MAX, &encoders), ReadStatus::kEndOfStream);
  const RecordingReplay::Stats st = replay->stats();
  EXPECT_EQ(st.depth_frames, 10u);
  EXPECT_EQ(st.color_frames, 4u);
  std::remove(path.c_str());
}

// Color on every frame, asked for on every third (as the mapping loop asks at keyframes): each
// frame asked gets its own color, not an earlier frame's left in the read-ahead.
TEST(RecordingReplay, AColorAskedForNowAndThenIsTheFramesOwn) {
  const std::string path = TempPath("every.tbrec");
  const Sample s = WriteRecording(path, 1);
  std::string error;
  auto replay = RecordingReplay::Open(path, &error);
  ASSERT_TRUE(replay) << error;
  DepthFrame depth;
  ColorFrame color;
  for (std::size_t i = 0; i < s.frames.size(); ++i) {
    const bool ask = i % 3 == 2;
    ASSERT_EQ(replay->camera().Read(ask ? &depth : nullptr, ask ? &color : nullptr),
              ReadStatus::kOk);
    if (!ask) continue;
    EXPECT_EQ(color.stamp_ns, s.frames[i].stamp_ns) << "frame " << i;
    EXPECT_EQ(color.rgb, s.colors[i].rgb) << "frame " << i;
  }
  std::remove(path.c_str());
}

// Two phases (hal/devices.hpp): frames consumed without images, and some of them then retrieved
// with their color, after the base's and gyro's samples up to the frame were drained.
TEST(RecordingReplay, RetrievesTheImagesOfAFrameReadWithoutThem) {
  const std::string path = TempPath("retrieve.tbrec");
  const Sample s = WriteRecording(path, 1);
  std::string error;
  auto replay = RecordingReplay::Open(path, &error);
  ASSERT_TRUE(replay) << error;
  DepthCamera& camera = replay->camera();
  ASSERT_TRUE(camera.CanRetrieve());
  DepthFrame depth;
  ColorFrame color;
  std::vector<WheelEncoderSample> encoders;
  for (std::size_t i = 0; i < s.frames.size(); ++i) {
    ASSERT_EQ(camera.Read(nullptr, nullptr), ReadStatus::kOk);
    EXPECT_EQ(camera.LastStampNs(), s.frames[i].stamp_ns);
    EXPECT_EQ(replay->base().ReadEncoders(camera.LastStampNs(), &encoders), ReadStatus::kOk);
    if (i % 2 == 1) continue;
    ASSERT_EQ(camera.Retrieve(&depth, &color), ReadStatus::kOk) << camera.LastError();
    EXPECT_EQ(depth.stamp_ns, s.frames[i].stamp_ns) << "frame " << i;
    EXPECT_EQ(depth.depth_m, s.frames[i].depth_m) << "frame " << i;
    EXPECT_EQ(color.stamp_ns, s.frames[i].stamp_ns) << "frame " << i;
    EXPECT_EQ(color.rgb, s.colors[i].rgb) << "frame " << i;
    EXPECT_EQ(camera.Retrieve(&depth, &color), ReadStatus::kError);  // taken already
  }
  std::remove(path.c_str());
}

TEST(RecordingReplay, ScanSourceOverReplayedDevicesMatchesTheRecordedStreams) {
  const std::string path = TempPath("source.tbrec");
  const Sample s = WriteRecording(path);
  std::string error;
  auto replay = RecordingReplay::Open(path, &error);
  ASSERT_TRUE(replay) << error;
  const RecordingHeader h = replay->header();
  DepthToScanOptions scan_options;
  scan_options.mode = ScanMode::kRow;
  scan_options.beams = 16;
  DeviceScanSource source(
      &replay->camera(), &replay->base(), &replay->gyro(), h.geometry, scan_options,
      OdometryOptions{}, std::nullopt,
      [&](std::int64_t t, slam::Pose2* p) { return replay->GroundTruthAt(t, p); });
  const DepthToScan direct(scan_options, h.geometry.camera, h.intrinsics);
  WheelOdometry odometry(h.geometry.wheels, OdometryOptions{});
  std::size_t e = 0, g = 0;
  for (const DepthFrame& f : s.frames) {
    slam::LaserScan expected;
    ScanReading reading;
    ASSERT_EQ(source.Next(&reading), ReadStatus::kOk) << source.LastError();
    const slam::LaserScan& scan = reading.scan;
    const slam::OdometryReading& odom = reading.odometry;
    ASSERT_TRUE(direct.Convert(f, &expected, &error));
    EXPECT_EQ(scan.stamp_ns, f.stamp_ns);
    for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
      EXPECT_TRUE(scan.ranges[i] == expected.ranges[i] ||
                  (std::isnan(scan.ranges[i]) && std::isnan(expected.ranges[i])));
    }
    for (; g < s.gyros.size() && s.gyros[g].stamp_ns <= f.stamp_ns; ++g)
      odometry.AddGyro(s.gyros[g]);
    for (; e < s.encoders.size() && s.encoders[e].stamp_ns <= f.stamp_ns; ++e)
      odometry.AddEncoders(s.encoders[e]);
    EXPECT_EQ(odom.pose.x, odometry.Reading(f.stamp_ns).pose.x);  // at the frame's time
    EXPECT_EQ(odom.stamp_ns, f.stamp_ns);
    slam::Pose2 truth;
    ASSERT_TRUE(reading.ground_truth);
    ASSERT_TRUE(replay->GroundTruthAt(f.stamp_ns, &truth));
    EXPECT_EQ(reading.ground_truth->x, truth.x);
  }
  EXPECT_GT(source.odometry().Latest().pose.x, 0.05);  // it moved: the ticks were replayed
  ScanReading end;
  EXPECT_EQ(source.Next(&end), ReadStatus::kEndOfStream);
  std::remove(path.c_str());
}

TEST(RecordingReplay, OpenErrorsNameTheFile) {
  std::string error;
  EXPECT_FALSE(RecordingReplay::Open("/no/such/recording.tbrec", &error));
  EXPECT_NE(error.find("/no/such/recording.tbrec"), std::string::npos) << error;
}

TEST(InterpolatePose, ExactBetweenAndGaps) {
  const std::vector<slam::StampedPose> poses = {
      {0, {0, 0, 3.0}}, {10, {1, 2, -3.0}}, {100, {5, 5, 0}}};
  slam::Pose2 p;
  ASSERT_TRUE(InterpolatePose(poses, 10, 0, &p));
  EXPECT_EQ(p.x, 1.0);
  ASSERT_TRUE(InterpolatePose(poses, 5, 20, &p));
  EXPECT_NEAR(p.x, 0.5, 1e-12);
  EXPECT_NEAR(std::abs(p.theta), M_PI, 1e-9);  // through +-pi, not through 0
  EXPECT_FALSE(InterpolatePose(poses, 50, 20, &p));
  EXPECT_FALSE(InterpolatePose(poses, -1, 20, &p));
  EXPECT_FALSE(InterpolatePose(poses, 101, 20, &p));
}

}  // namespace
}  // namespace testbed::hal
