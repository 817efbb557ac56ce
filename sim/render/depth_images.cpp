#include "sim/render/depth_images.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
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

}  // namespace

bool DepthMillimetres(const hal::DepthFrame& depth, std::vector<std::uint16_t>* mm,
                      std::string* error) {
  if (!CheckDepth(depth, error)) return false;
  mm->resize(depth.depth_m.size());
  for (std::size_t i = 0; i < depth.depth_m.size(); ++i) {
    const double rounded = std::round(depth.depth_m[i] * 1000.0);
    (*mm)[i] = static_cast<std::uint16_t>(std::clamp(rounded, 0.0, 65535.0));
  }
  return true;
}

bool ColorizeDepth(const hal::DepthFrame& depth, double max_depth_m, std::vector<std::uint8_t>* rgb,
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
  cv::Mat rgb_image;
  cv::cvtColor(colored, rgb_image, cv::COLOR_BGR2RGB);
  rgb->assign(rgb_image.data, rgb_image.data + rgb_image.total() * rgb_image.elemSize());
  return true;
}

}  // namespace testbed::sim
