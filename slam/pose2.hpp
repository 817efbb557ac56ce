// SE(2) pose and the few operations on it that the whole project shares.
#pragma once

#include <cmath>

namespace testbed::slam {

/// Planar pose: position (x, y) in metres and heading theta in radians, counter-clockwise from +x.
/// Unless a name says otherwise, a pose is the base frame expressed in the map (world) frame.
struct Pose2 {
  double x = 0.0;      ///< metres
  double y = 0.0;      ///< metres
  double theta = 0.0;  ///< radians, normalised to [-pi, pi) by the functions below
};

/// Wraps an angle in radians to [-pi, pi).
inline double NormalizeAngle(double a) {
  a = std::fmod(a + M_PI, 2.0 * M_PI);
  if (a < 0.0) a += 2.0 * M_PI;
  return a - M_PI;
}

/// a * b: the pose b, given in frame a, expressed in a's parent frame.
inline Pose2 Compose(const Pose2& a, const Pose2& b) {
  const double c = std::cos(a.theta), s = std::sin(a.theta);
  return {a.x + c * b.x - s * b.y, a.y + s * b.x + c * b.y, NormalizeAngle(a.theta + b.theta)};
}

/// a^-1.
inline Pose2 Inverse(const Pose2& a) {
  const double c = std::cos(a.theta), s = std::sin(a.theta);
  return {-c * a.x - s * a.y, s * a.x - c * a.y, NormalizeAngle(-a.theta)};
}

/// a^-1 * b: the pose b expressed in frame a (the relative motion from a to b).
inline Pose2 Between(const Pose2& a, const Pose2& b) { return Compose(Inverse(a), b); }

}  // namespace testbed::slam
