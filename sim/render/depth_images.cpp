#include "sim/render/depth_images.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

namespace testbed::sim {
namespace {

bool CheckDepth(const hal::DepthFrame& d, std::string* error) {
  const hal::CameraIntrinsics& k = d.intrinsics;
  if (k.width <= 0 || k.height <= 0 ||
      d.depth_m.size() != static_cast<std::size_t>(k.width) * k.height) {
    *error = "depth image: " + std::to_string(d.depth_m.size()) + " values for a " +
             std::to_string(k.width) + "x" + std::to_string(k.height) + " image";
    return false;
  }
  return true;
}

bool Encode(const cv::Mat& image, std::string* png, std::string* error) {
  std::vector<unsigned char> bytes;
  try {
    if (!cv::imencode(".png", image, bytes)) {
      *error = "PNG encoding failed";
      return false;
    }
  } catch (const cv::Exception& e) {
    *error = std::string("PNG encoding failed: ") + e.what();
    return false;
  }
  png->assign(bytes.begin(), bytes.end());
  return true;
}

}  // namespace

bool EncodeDepthPng16(const hal::DepthFrame& depth, std::string* png, std::string* error) {
  if (!CheckDepth(depth, error)) return false;
  const hal::CameraIntrinsics& k = depth.intrinsics;
  cv::Mat image(k.height, k.width, CV_16UC1);
  for (int v = 0; v < k.height; ++v) {
    auto* row = image.ptr<std::uint16_t>(v);
    for (int u = 0; u < k.width; ++u) {
      const double mm =
          std::round(depth.depth_m[static_cast<std::size_t>(v) * k.width + u] * 1000.0);
      row[u] = static_cast<std::uint16_t>(std::clamp(mm, 0.0, 65535.0));
    }
  }
  return Encode(image, png, error);
}

bool EncodeDepthColorizedPng(const hal::DepthFrame& depth, double max_depth_m, std::string* png,
                             std::string* error) {
  if (!CheckDepth(depth, error)) return false;
  if (!(max_depth_m > 0.0)) {
    *error = "colorised depth: the maximum depth must be > 0 m";
    return false;
  }
  const hal::CameraIntrinsics& k = depth.intrinsics;
  cv::Mat scaled(k.height, k.width, CV_8UC1);
  cv::Mat missing(k.height, k.width, CV_8UC1);
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const double z = depth.depth_m[static_cast<std::size_t>(v) * k.width + u];
      scaled.at<std::uint8_t>(v, u) =
          static_cast<std::uint8_t>(std::clamp(std::round(z / max_depth_m * 255.0), 0.0, 255.0));
      missing.at<std::uint8_t>(v, u) = z > 0.0 ? 0 : 255;
    }
  }
  cv::Mat colored;
  cv::applyColorMap(scaled, colored, cv::COLORMAP_TURBO);  // BGR
  colored.setTo(cv::Scalar(0, 0, 0), missing);
  return Encode(colored, png, error);
}

bool EncodeColorPng(const hal::ColorFrame& color, std::string* png, std::string* error) {
  if (color.width <= 0 || color.height <= 0 ||
      color.rgb.size() != static_cast<std::size_t>(color.width) * color.height * 3) {
    *error = "color image: " + std::to_string(color.rgb.size()) + " bytes for a " +
             std::to_string(color.width) + "x" + std::to_string(color.height) + " RGB image";
    return false;
  }
  // OpenCV encodes BGR: swap the channels of a copy.
  cv::Mat rgb(color.height, color.width, CV_8UC3, const_cast<std::uint8_t*>(color.rgb.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  return Encode(bgr, png, error);
}

}  // namespace testbed::sim
