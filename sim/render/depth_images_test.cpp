#include "sim/render/depth_images.hpp"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

namespace testbed::sim {
namespace {

cv::Mat Decode(const std::string& png) {
  const std::vector<unsigned char> bytes(png.begin(), png.end());
  return cv::imdecode(bytes, cv::IMREAD_UNCHANGED);
}

hal::DepthFrame Ramp() {
  hal::DepthFrame f;
  f.intrinsics = {4, 2, 500.0, 500.0, 1.5, 0.5};
  f.depth_m = {0.0f, 0.8f, 1.2344f, 3.5f, 5.0f, 65.0f, 70.0f, 0.0004f};
  return f;
}

TEST(DepthImages, Depth16IsMillimetresRowMajorFromTheTop) {
  std::string png, error;
  ASSERT_TRUE(EncodeDepthPng16(Ramp(), &png, &error)) << error;
  const cv::Mat image = Decode(png);
  ASSERT_EQ(image.type(), CV_16UC1);
  ASSERT_EQ(image.cols, 4);
  ASSERT_EQ(image.rows, 2);
  const std::uint16_t expected[2][4] = {{0, 800, 1234, 3500}, {5000, 65000, 65535, 0}};
  for (int v = 0; v < 2; ++v) {
    for (int u = 0; u < 4; ++u) EXPECT_EQ(image.at<std::uint16_t>(v, u), expected[v][u]);
  }
}

TEST(DepthImages, ColorizedMarksMissingDepthBlack) {
  std::string png, error;
  ASSERT_TRUE(EncodeDepthColorizedPng(Ramp(), 3.5, &png, &error)) << error;
  const cv::Mat image = Decode(png);
  ASSERT_EQ(image.type(), CV_8UC3);
  EXPECT_EQ(image.at<cv::Vec3b>(0, 0), cv::Vec3b(0, 0, 0));  // no measurement
  EXPECT_NE(image.at<cv::Vec3b>(0, 1), cv::Vec3b(0, 0, 0));
  EXPECT_NE(image.at<cv::Vec3b>(0, 1), image.at<cv::Vec3b>(0, 3));  // 0.8 m and 3.5 m differ
  EXPECT_FALSE(EncodeDepthColorizedPng(Ramp(), 0.0, &png, &error));
}

TEST(DepthImages, ColorKeepsRgbOrder) {
  hal::ColorFrame c;
  c.width = 2;
  c.height = 1;
  c.rgb = {255, 0, 0, 0, 0, 255};  // red, blue
  std::string png, error;
  ASSERT_TRUE(EncodeColorPng(c, &png, &error)) << error;
  const cv::Mat image = Decode(png);  // OpenCV decodes to BGR
  EXPECT_EQ(image.at<cv::Vec3b>(0, 0), cv::Vec3b(0, 0, 255));
  EXPECT_EQ(image.at<cv::Vec3b>(0, 1), cv::Vec3b(255, 0, 0));
}

TEST(DepthImages, InconsistentFramesAreErrors) {
  hal::DepthFrame f = Ramp();
  f.depth_m.pop_back();
  std::string png, error;
  EXPECT_FALSE(EncodeDepthPng16(f, &png, &error));
  EXPECT_NE(error.find("7 values for a 4x2 image"), std::string::npos) << error;
  hal::ColorFrame c;
  c.width = 2;
  c.height = 2;
  EXPECT_FALSE(EncodeColorPng(c, &png, &error));
}

}  // namespace
}  // namespace testbed::sim
