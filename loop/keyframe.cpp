#include "loop/keyframe.hpp"

#include <algorithm>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

namespace testbed::loop {
namespace {

// The depth at (u, v) when its 3 x 3 neighbourhood is fully measured and flat enough; else 0.
float StableDepth(const cv::Mat& depth, int u, int v, const KeyframeOptions& o) {
  if (u < 1 || v < 1 || u >= depth.cols - 1 || v >= depth.rows - 1) return 0.0f;
  float lo = 1e9f, hi = 0.0f;
  for (int dv = -1; dv <= 1; ++dv) {
    const float* row = depth.ptr<float>(v + dv);
    for (int du = -1; du <= 1; ++du) {
      const float d = row[u + du];
      if (!(d > 0.0f)) return 0.0f;
      lo = std::min(lo, d);
      hi = std::max(hi, d);
    }
  }
  if (hi - lo > o.max_depth_spread_m) return 0.0f;
  const float d = depth.at<float>(v, u);
  return d >= o.min_depth_m && d <= o.max_depth_m ? d : 0.0f;
}

}  // namespace

Keyframe ExtractKeyframe(const RgbdFrame& frame, const PinholeCamera& camera,
                         const CameraExtrinsics& extrinsics, const KeyframeOptions& options) {
  Keyframe kf;
  kf.stamp_ns = frame.stamp_ns;
  if (frame.rgb.empty() || frame.rgb.type() != CV_8UC3 || frame.depth.type() != CV_32FC1 ||
      frame.rgb.size() != frame.depth.size()) {
    return kf;
  }
  cv::Mat gray;
  cv::cvtColor(frame.rgb, gray, cv::COLOR_RGB2GRAY);
  cv::Ptr<cv::ORB> orb = cv::ORB::create(options.features);
  std::vector<cv::KeyPoint> detected;
  orb->detect(gray, detected);
  // Keep the keypoints with a 3-D point, then describe only those.
  std::vector<cv::KeyPoint> kept;
  std::vector<Eigen::Vector3d> points;  // of `kept`
  for (const cv::KeyPoint& k : detected) {
    const int u = cvRound(k.pt.x), v = cvRound(k.pt.y);
    const float d = StableDepth(frame.depth, u, v, options);
    if (d <= 0.0f) continue;
    const Eigen::Vector3d optical((k.pt.x - camera.cx) * d / camera.fx,
                                  (k.pt.y - camera.cy) * d / camera.fy, d);
    points.push_back(extrinsics.rotation * optical + extrinsics.translation);
    kept.push_back(k);
  }
  if (kept.empty()) return kf;
  // compute() may drop keypoints near the border: keep the points of the survivors only. Each
  // keypoint's class_id carries its index into `kept`.
  for (std::size_t i = 0; i < kept.size(); ++i) kept[i].class_id = static_cast<int>(i);
  orb->compute(gray, kept, kf.descriptors);
  for (const cv::KeyPoint& k : kept)
    kf.points.push_back(points[static_cast<std::size_t>(k.class_id)]);
  return kf;
}

}  // namespace testbed::loop
