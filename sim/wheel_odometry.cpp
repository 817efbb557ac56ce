#include "sim/wheel_odometry.hpp"

#include <cmath>

namespace testbed::sim {

std::vector<slam::StampedPose> IntegrateWheelOdometry(
    const std::vector<hal::WheelEncoderSample>& samples, const RobotProfile& profile,
    const slam::Pose2& start) {
  std::vector<slam::StampedPose> out;
  if (samples.empty()) return out;
  const double m_per_tick = 2.0 * M_PI * profile.wheel_radius_m / profile.ticks_per_rev;
  double x = start.x, y = start.y, theta = start.theta;
  out.push_back({samples[0].stamp_ns, start});
  for (std::size_t i = 1; i < samples.size(); ++i) {
    const double sl = TickDelta(samples[i - 1].left_ticks, samples[i].left_ticks) * m_per_tick;
    const double sr = TickDelta(samples[i - 1].right_ticks, samples[i].right_ticks) * m_per_tick;
    const double ds = 0.5 * (sl + sr), dth = (sr - sl) / profile.track_width_m;
    x += ds * std::cos(theta + 0.5 * dth);
    y += ds * std::sin(theta + 0.5 * dth);
    theta += dth;
    out.push_back({samples[i].stamp_ns, {x, y, slam::NormalizeAngle(theta)}});
  }
  return out;
}

}  // namespace testbed::sim
