#include "sim/render/depth_images.hpp"

#include <gtest/gtest.h>

namespace testbed::sim {
namespace {

hal::DepthFrame Ramp() {
  hal::DepthFrame f;
  f.intrinsics = {4, 2, 500.0, 500.0, 1.5, 0.5};
  f.depth_m = {0.0f, 0.8f, 1.2344f, 3.5f, 5.0f, 65.0f, 70.0f, 0.0004f};
  return f;
}

TEST(DepthImages, MillimetresAreRoundedAndClampedRowMajorFromTheTop) {
  std::vector<std::uint16_t> mm;
  std::string error;
  ASSERT_TRUE(DepthMillimetres(Ramp(), &mm, &error)) << error;
  EXPECT_EQ(mm, (std::vector<std::uint16_t>{0, 800, 1234, 3500, 5000, 65000, 65535, 0}));
}

TEST(DepthImages, ColorizedMarksMissingDepthBlack) {
  std::vector<std::uint8_t> rgb;
  std::string error;
  ASSERT_TRUE(ColorizeDepth(Ramp(), 3.5, &rgb, &error)) << error;
  ASSERT_EQ(rgb.size(), 8u * 3u);
  auto pixel = [&](int i) {
    return std::vector<std::uint8_t>(rgb.begin() + 3 * i, rgb.begin() + 3 * i + 3);
  };
  const std::vector<std::uint8_t> black{0, 0, 0};
  EXPECT_EQ(pixel(0), black);  // no measurement
  EXPECT_NE(pixel(1), black);
  EXPECT_NE(pixel(1), pixel(3));  // 0.8 m and 3.5 m differ
  // Turbo runs from blue (near) to red (far): RGB order, not OpenCV's BGR.
  EXPECT_GT(pixel(1)[2], pixel(1)[0]);
  EXPECT_GT(pixel(3)[0], pixel(3)[2]);
  EXPECT_FALSE(ColorizeDepth(Ramp(), 0.0, &rgb, &error));
}

TEST(DepthImages, InconsistentFramesAreErrors) {
  hal::DepthFrame f = Ramp();
  f.depth_m.pop_back();
  std::vector<std::uint16_t> mm;
  std::string error;
  EXPECT_FALSE(DepthMillimetres(f, &mm, &error));
  EXPECT_NE(error.find("7 values for a 4x2 image"), std::string::npos) << error;
}

}  // namespace
}  // namespace testbed::sim
