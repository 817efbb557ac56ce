// The OpenNI2 backend against OpenNI2's `Dummy` device, which Debian's libopenni2-0 ships
// (OpenNI2/Drivers/libDummyDevice.so next to libOpenNI2.so, found through /etc/openni2/OpenNI.ini's
// default repository; nothing to set up). It streams 320x240@30 depth (row 0 at 2000 mm, a small
// patch near 1000 mm, the rest 0) and color, with timestamps of 33000 us per frame index, and
// reports no field of view, no registration and no mirroring control.
#include "drivers/openni2/openni2_camera.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "drivers/common/device_clock.hpp"
#include "drivers/openni2/openni2_modes.hpp"

// Under -fsanitize=address, LeakSanitizer reports what OpenNI2 and its drivers allocate and never
// free (their own bookkeeping; OpenNI2 is never shut down, see openni2_camera.hpp): not ours.
extern "C" const char* __lsan_default_suppressions() {
  return "leak:libOpenNI2.so\nleak:libDummyDevice.so\nleak:libPS1080.so\nleak:libPSLink.so\n"
         "leak:libOniFile.so\n";
}

namespace testbed::drivers {
namespace {

std::unique_ptr<OpenNI2Camera> OpenDummy(OpenNI2CameraOptions options, const hal::Clock* clock) {
  options.uri = "Dummy";
  std::string error;
  auto camera = MakeOpenNI2Camera(options, clock, &error);
  EXPECT_TRUE(camera) << error
                      << "\n(the Dummy device comes with libopenni2-0: "
                         "<libdir>/OpenNI2/Drivers/libDummyDevice.so)";
  return camera;
}

TEST(OpenNI2Camera, DummyStreamsDepthInMetresOnTheRobotClock) {
  SteadyClock clock;
  const std::int64_t t_open = clock.NowNs();
  auto camera = OpenDummy({}, &clock);
  ASSERT_TRUE(camera);
  const OpenNI2CameraInfo& info = camera->info();
  EXPECT_EQ(info.uri, "Dummy");
  EXPECT_EQ(info.depth_mode, "320x240@30 (depth 1 mm)");  // the closest to the 640x480@30 asked
  EXPECT_EQ(info.fps, 30);
  EXPECT_FALSE(info.is_file);
  EXPECT_FALSE(info.mirrored);
  EXPECT_FALSE(info.registered);       // the Dummy cannot register
  EXPECT_FALSE(info.fov_from_device);  // it reports a zero field of view: the fallback is used
  const hal::CameraIntrinsics expected =
      IntrinsicsFromFov(320, 240, 58.0 * M_PI / 180.0, 45.0 * M_PI / 180.0);
  const hal::CameraIntrinsics k = camera->Intrinsics();
  EXPECT_EQ(k.width, 320);
  EXPECT_EQ(k.height, 240);
  EXPECT_DOUBLE_EQ(k.fx, expected.fx);
  EXPECT_DOUBLE_EQ(k.fy, expected.fy);

  std::int64_t last_stamp = 0;
  int color_frames = 0;
  for (int i = 0; i < 6; ++i) {
    hal::DepthFrame depth;
    hal::ColorFrame color;
    ASSERT_EQ(camera->Read(&depth, &color), hal::ReadStatus::kOk) << camera->LastError();
    ASSERT_EQ(depth.depth_m.size(), 320u * 240u);
    EXPECT_EQ(depth.intrinsics.fx, k.fx);
    // Row 0 is 2000 mm; every other value is a whole number of millimetres (0: no return).
    for (int u = 0; u < 320; ++u) ASSERT_FLOAT_EQ(depth.depth_m[u], 2.0f);
    int near_1m = 0;
    for (float d : depth.depth_m) {
      ASSERT_NEAR(d * 1000.0f, std::round(d * 1000.0f), 1e-3f);
      near_1m += d > 0.9f && d < 1.1f;
    }
    EXPECT_GT(near_1m, 0);
    // A stamp is never later than the frame's arrival nor earlier than the first arrival.
    EXPECT_GE(depth.stamp_ns, t_open);
    EXPECT_LE(depth.stamp_ns, clock.NowNs());
    EXPECT_GT(depth.stamp_ns, last_stamp);
    last_stamp = depth.stamp_ns;
    if (!color.rgb.empty()) {  // color is optional per frame (none within a frame period: empty)
      ++color_frames;
      EXPECT_EQ(color.width, 320);
      EXPECT_EQ(color.height, 240);
      EXPECT_EQ(color.rgb.size(), 320u * 240u * 3u);
    }
  }
  EXPECT_GE(color_frames, 3);  // the Dummy streams color at the depth rate
  EXPECT_EQ(camera->stats().frames, 6);
  EXPECT_EQ(camera->stats().reconnects, 0);
  EXPECT_FALSE(camera->info().color_mode.empty());
}

// Two phases (hal/devices.hpp): a frame consumed without images, then its depth fetched, stamped
// as the read reported; a second Retrieve, or one after a read with images, is refused.
TEST(OpenNI2Camera, RetrievesTheDepthOfAFrameReadWithoutIt) {
  auto camera = OpenDummy({}, nullptr);
  ASSERT_TRUE(camera);
  ASSERT_TRUE(camera->CanRetrieve());
  hal::DepthFrame depth;
  EXPECT_EQ(camera->Retrieve(&depth, nullptr), hal::ReadStatus::kError);  // nothing read yet
  ASSERT_EQ(camera->Read(nullptr, nullptr), hal::ReadStatus::kOk) << camera->LastError();
  const std::int64_t stamp = camera->LastStampNs();
  ASSERT_EQ(camera->Retrieve(&depth, nullptr), hal::ReadStatus::kOk) << camera->LastError();
  EXPECT_EQ(depth.stamp_ns, stamp);
  ASSERT_EQ(depth.depth_m.size(), 320u * 240u);
  for (int u = 0; u < 320; ++u) ASSERT_FLOAT_EQ(depth.depth_m[u], 2.0f);
  EXPECT_EQ(camera->Retrieve(&depth, nullptr), hal::ReadStatus::kError);
  EXPECT_FALSE(camera->LastError().empty());
  ASSERT_EQ(camera->Read(&depth, nullptr), hal::ReadStatus::kOk) << camera->LastError();
  EXPECT_EQ(camera->Retrieve(&depth, nullptr), hal::ReadStatus::kError);
}

TEST(OpenNI2Camera, CountsFramesDroppedWhileNobodyRead) {
  auto camera = OpenDummy({}, nullptr);
  ASSERT_TRUE(camera);
  hal::DepthFrame depth;
  ASSERT_EQ(camera->Read(&depth, nullptr), hal::ReadStatus::kOk) << camera->LastError();
  ASSERT_EQ(camera->Read(&depth, nullptr), hal::ReadStatus::kOk) << camera->LastError();
  const std::int64_t before = camera->stats().frames_dropped;
  // Nine frame periods without reading: OpenNI2 keeps the latest frame only, so the next one read
  // is several frame periods after the last (the count is >= 1 unless the Dummy stalled 10
  // periods).
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ASSERT_EQ(camera->Read(&depth, nullptr), hal::ReadStatus::kOk) << camera->LastError();
  EXPECT_GE(camera->stats().frames_dropped - before, 1);
}

TEST(OpenNI2Camera, TimeoutIsAnErrorAndTheDeviceIsReopened) {
  OpenNI2CameraOptions options;
  options.read_timeout_ms = 1;  // far below the Dummy's 33 ms frame period
  options.reconnect_interval_ms = 0;
  options.color = false;
  auto camera = OpenDummy(options, nullptr);
  ASSERT_TRUE(camera);
  hal::DepthFrame depth;
  int errors = 0;
  for (int i = 0; i < 20 && camera->stats().reconnects < 1; ++i) {
    if (camera->Read(&depth, nullptr) == hal::ReadStatus::kError) ++errors;
  }
  EXPECT_GE(errors, 1);
  EXPECT_GE(camera->stats().timeouts, 1);
  EXPECT_GE(camera->stats().reconnects, 1);
  EXPECT_NE(camera->LastError().find("no depth frame from Dummy"), std::string::npos)
      << camera->LastError();
}

TEST(OpenNI2Camera, MissingDeviceErrorListsWhatOpenNI2Found) {
  for (const std::string uri : {"1d27/0601@99/99", "serial:NO-SUCH-SERIAL"}) {
    OpenNI2CameraOptions options;
    options.uri = uri;
    std::string error;
    EXPECT_FALSE(MakeOpenNI2Camera(options, nullptr, &error));
    EXPECT_NE(error.find("cannot open '" + uri + "'"), std::string::npos) << error;
    EXPECT_NE(error.find("OpenNI2 found "), std::string::npos) << error;
    RecordProperty("error", error);
  }
}

}  // namespace
}  // namespace testbed::drivers
