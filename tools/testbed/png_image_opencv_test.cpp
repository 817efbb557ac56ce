// hal/png_image's files read by another decoder, OpenCV's (libpng): the formats `testbed render`
// writes besides the report's RGB (report_image_test.cpp).
#include <gtest/gtest.h>

#include <cstdint>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "hal/png_image.hpp"

namespace testbed::hal {
namespace {

cv::Mat Decode(const std::string& png) {
  const std::vector<uchar> bytes(png.begin(), png.end());
  return cv::imdecode(bytes, cv::IMREAD_UNCHANGED);
}

TEST(PngImageOpenCv, SixteenBitGrayDecodesToTheSamples) {
  const std::vector<std::uint16_t> mm{0, 800, 1234, 3500, 5000, 65000, 65535, 1};
  std::string png, error;
  ASSERT_TRUE(EncodePng16(4, 2, mm, &png, &error)) << error;
  const cv::Mat image = Decode(png);
  ASSERT_EQ(image.type(), CV_16UC1);
  ASSERT_EQ(image.cols, 4);
  ASSERT_EQ(image.rows, 2);
  for (int v = 0; v < 2; ++v) {
    for (int u = 0; u < 4; ++u) EXPECT_EQ(image.at<std::uint16_t>(v, u), mm[v * 4 + u]);
  }
}

TEST(PngImageOpenCv, RgbAndGrayDecodeToTheSamples) {
  std::string png, error;
  ASSERT_TRUE(EncodePng8(2, 1, 3, {255, 0, 0, 0, 0, 255}, &png, &error)) << error;
  const cv::Mat rgb = Decode(png);  // OpenCV decodes to BGR
  ASSERT_EQ(rgb.type(), CV_8UC3);
  EXPECT_EQ(rgb.at<cv::Vec3b>(0, 0), cv::Vec3b(0, 0, 255));
  EXPECT_EQ(rgb.at<cv::Vec3b>(0, 1), cv::Vec3b(255, 0, 0));
  ASSERT_TRUE(EncodePng8(3, 2, 1, {0, 1, 2, 253, 254, 255}, &png, &error)) << error;
  const cv::Mat gray = Decode(png);
  ASSERT_EQ(gray.type(), CV_8UC1);
  EXPECT_EQ(gray.at<std::uint8_t>(1, 2), 255);
  EXPECT_EQ(gray.at<std::uint8_t>(0, 1), 1);
}

}  // namespace
}  // namespace testbed::hal
