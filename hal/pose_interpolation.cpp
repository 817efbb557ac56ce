#include "hal/pose_interpolation.hpp"

#include <algorithm>

namespace testbed::hal {

bool InterpolatePose(const std::vector<slam::StampedPose>& poses, std::int64_t stamp_ns,
                     std::int64_t max_gap_ns, slam::Pose2* pose) {
  const auto it =
      std::lower_bound(poses.begin(), poses.end(), stamp_ns,
                       [](const slam::StampedPose& p, std::int64_t t) { return p.stamp_ns < t; });
  if (it != poses.end() && it->stamp_ns == stamp_ns) {
    *pose = it->pose;
    return true;
  }
  if (it == poses.begin() || it == poses.end()) return false;
  const slam::StampedPose& a = *(it - 1);
  const slam::StampedPose& b = *it;
  if (b.stamp_ns - a.stamp_ns > max_gap_ns) return false;
  const double f =
      static_cast<double>(stamp_ns - a.stamp_ns) / static_cast<double>(b.stamp_ns - a.stamp_ns);
  pose->x = a.pose.x + f * (b.pose.x - a.pose.x);
  pose->y = a.pose.y + f * (b.pose.y - a.pose.y);
  pose->theta =
      slam::NormalizeAngle(a.pose.theta + f * slam::NormalizeAngle(b.pose.theta - a.pose.theta));
  return true;
}

}  // namespace testbed::hal
