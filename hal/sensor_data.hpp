// Plain data that crosses the hardware abstraction layer. Timestamps: integer nanoseconds on the
// robot clock (`stamp_ns`), as everywhere in the project.
#pragma once

#include <cstdint>
#include <vector>

namespace testbed::hal {

/// Pinhole intrinsics of a depth (and registered color) image, in pixels. Optical frame: +z
/// forward, +x right, +y down; pixel (u, v) has column u, row v, and the ray
/// ((u - cx) / fx, (v - cy) / fy, 1).
struct CameraIntrinsics {
  int width = 0;
  int height = 0;
  double fx = 0.0;
  double fy = 0.0;
  double cx = 0.0;
  double cy = 0.0;
};

/// A depth image: row-major, `width * height` values of depth along the optical axis (z, not ray
/// length) in metres; 0 means no measurement (out of range, dropout, shadow).
struct DepthFrame {
  std::int64_t stamp_ns = 0;
  CameraIntrinsics intrinsics;
  std::vector<float> depth_m;
};

/// A color image registered to the depth image (same intrinsics and size): row-major RGB, 3 bytes a
/// pixel.
struct ColorFrame {
  std::int64_t stamp_ns = 0;
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;
};

/// Raw wheel encoder counters, as a Kobuki base reports them: 16-bit, wrapping around.
struct WheelEncoderSample {
  std::int64_t stamp_ns = 0;
  std::uint16_t left_ticks = 0;
  std::uint16_t right_ticks = 0;
};

/// A gyro reading about the base's vertical axis (counter-clockwise positive).
struct GyroSample {
  std::int64_t stamp_ns = 0;
  double yaw_rate = 0.0;   ///< rad/s
  bool has_angle = false;  ///< true when the device also integrates a heading (Kobuki does)
  double yaw_angle = 0.0;  ///< radians, valid when has_angle
};

/// A velocity command for a differential base.
struct VelocityCommand {
  double linear = 0.0;   ///< m/s, forward
  double angular = 0.0;  ///< rad/s, counter-clockwise
};

}  // namespace testbed::hal
