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
  // Differences of stamps as unsigned: stamps of opposite signs (CARMEN allows +-9.2e9 s) can be
  // further apart than int64 holds, and b > a, so the unsigned difference is exact.
  const auto since = [](std::int64_t from, std::int64_t to) {
    return static_cast<std::uint64_t>(to) - static_cast<std::uint64_t>(from);
  };
  const std::uint64_t gap = since(a.stamp_ns, b.stamp_ns);
  if (max_gap_ns < 0 || gap > static_cast<std::uint64_t>(max_gap_ns)) return false;
  const double f = static_cast<double>(since(a.stamp_ns, stamp_ns)) / static_cast<double>(gap);
  pose->x = a.pose.x + f * (b.pose.x - a.pose.x);
  pose->y = a.pose.y + f * (b.pose.y - a.pose.y);
  pose->theta =
      slam::NormalizeAngle(a.pose.theta + f * slam::NormalizeAngle(b.pose.theta - a.pose.theta));
  return true;
}

}  // namespace testbed::hal
