// A keyframe for place recognition: ORB features of a registered color + depth frame, each with
// its 3-D point in the robot's base frame. OpenCV and Eigen only (no testbed layer below).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

namespace testbed::loop {

/// Pinhole intrinsics of the (registered) color and depth images, pixels. Optical frame: +z
/// forward, +x right, +y down.
struct PinholeCamera {
  double fx = 0.0;
  double fy = 0.0;
  double cx = 0.0;
  double cy = 0.0;
};

/// Where the camera sits: p_base = rotation * p_optical + translation (m). Base frame: x forward,
/// y left, z up, origin on the floor.
struct CameraExtrinsics {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
};

/// One registered frame: `rgb` CV_8UC3 (R, G, B), `depth` CV_32FC1 in metres along the optical
/// axis (0 = no measurement), the same size. The Mats may wrap the caller's buffers.
struct RgbdFrame {
  std::int64_t stamp_ns = 0;
  cv::Mat rgb;
  cv::Mat depth;
};

struct KeyframeOptions {
  int features = 600;        ///< ORB keypoints detected per frame (before the depth check)
  double min_depth_m = 0.5;  ///< m: nearer points are dropped (the Xtion's minimum range)
  double max_depth_m = 4.0;  ///< m: farther points are too noisy to verify a pose with
  /// m: a keypoint whose 3 x 3 depth neighbourhood spans more than this lies on a depth edge (which
  /// side it belongs to is ambiguous): dropped.
  double max_depth_spread_m = 0.08;
};

/// The features of one frame that have a 3-D point.
struct Keyframe {
  std::int64_t stamp_ns = 0;
  double travelled_m = 0.0;             ///< the caller's path length at the frame (odometry)
  std::vector<Eigen::Vector3d> points;  ///< base frame, m, one per descriptor row
  cv::Mat descriptors;                  ///< CV_8U, 32 bytes (ORB) a row
};

/// Detects ORB features on the frame's gray image and keeps those with a valid depth, as 3-D
/// points in the base frame. An empty or mis-sized frame gives a keyframe without features.
Keyframe ExtractKeyframe(const RgbdFrame& frame, const PinholeCamera& camera,
                         const CameraExtrinsics& extrinsics, const KeyframeOptions& options);

}  // namespace testbed::loop
