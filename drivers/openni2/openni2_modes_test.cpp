#include "drivers/openni2/openni2_modes.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace testbed::drivers {
namespace {

// The Xtion PRO LIVE's depth modes (1 mm and 100 um formats), as PS1080 lists them.
const std::vector<VideoModeSpec> kXtion = {
    {320, 240, 30, 100}, {320, 240, 60, 100}, {640, 480, 30, 100}, {160, 120, 30, 100},
    {320, 240, 30, 101}, {320, 240, 60, 101}, {640, 480, 30, 101}, {320, 240, 30, 102},
};
const std::vector<int> kDepthFormats = {100, 101};

TEST(OpenNI2Modes, PicksTheRequestedModeWhenOffered) {
  EXPECT_EQ(ChooseVideoMode(kXtion, {640, 480, 30, 0}, kDepthFormats), 2);
  EXPECT_EQ(ChooseVideoMode(kXtion, {320, 240, 60, 0}, kDepthFormats), 1);
  EXPECT_EQ(ChooseVideoMode(kXtion, {320, 240, 60, 0}, {101, 100}), 5);  // format preference
}

TEST(OpenNI2Modes, FallsBackToTheClosestMode) {
  // 640x480@60 does not exist: the resolution wins over the rate.
  EXPECT_EQ(ChooseVideoMode(kXtion, {640, 480, 60, 0}, kDepthFormats), 2);
  // The Dummy device offers a single 320x240@30 mode: that one, whatever is asked.
  const std::vector<VideoModeSpec> dummy = {{320, 240, 30, 100}};
  EXPECT_EQ(ChooseVideoMode(dummy, {640, 480, 30, 0}, kDepthFormats), 0);
  // No mode in an accepted format.
  EXPECT_EQ(ChooseVideoMode(dummy, {320, 240, 30, 0}, {200}), -1);
  EXPECT_EQ(Describe(dummy[0]), "320x240@30 (depth 1 mm)");
}

TEST(OpenNI2Modes, IntrinsicsFromFieldOfView) {
  // 90 x 60 degrees at 640x480: fx = 320 / tan(45 deg) = 320, fy = 240 / tan(30 deg) = 415.69.
  const hal::CameraIntrinsics k = IntrinsicsFromFov(640, 480, M_PI / 2, M_PI / 3);
  EXPECT_EQ(k.width, 640);
  EXPECT_EQ(k.height, 480);
  EXPECT_NEAR(k.fx, 320.0, 1e-9);
  EXPECT_NEAR(k.fy, 240.0 * std::sqrt(3.0), 1e-9);
  EXPECT_DOUBLE_EQ(k.cx, 319.5);
  EXPECT_DOUBLE_EQ(k.cy, 239.5);
}

TEST(OpenNI2Modes, DroppedFramesFromTimestampGaps) {
  EXPECT_EQ(DroppedFramesBetween(33000, 66000, 30), 0);   // the next frame
  EXPECT_EQ(DroppedFramesBetween(33000, 80000, 30), 0);   // late by 0.4 periods: jitter
  EXPECT_EQ(DroppedFramesBetween(33000, 132000, 30), 2);  // 3 periods: 2 frames missing
  EXPECT_EQ(DroppedFramesBetween(0, 1000000, 60), 59);    // a second of nothing at 60 Hz
  EXPECT_EQ(DroppedFramesBetween(66000, 33000, 30), 0);   // backwards (restart): not a drop
}

}  // namespace
}  // namespace testbed::drivers
