#include "drivers/kobuki/kinematic_world.hpp"

#include <cmath>

namespace testbed::drivers {

KinematicWorld::KinematicWorld(const KinematicWorldOptions& options)
    : options_(options),
      left_rad_(options.start_wheel_angle_rad),
      right_rad_(options.start_wheel_angle_rad) {}

bool KinematicWorld::AdvanceTo(std::int64_t time_ns, KobukiWorldState* state) {
  std::lock_guard<std::mutex> lock(mutex_);
  const double dt = static_cast<double>(time_ns - last_ns_) * 1e-9;
  last_ns_ = time_ns;
  left_rad_ += wheels_.left_m_s / options_.wheel_radius_m * dt;
  right_rad_ += wheels_.right_m_s / options_.wheel_radius_m * dt;
  const double rate = (wheels_.right_m_s - wheels_.left_m_s) / options_.wheel_base_m;  // eq. (3)
  yaw_rad_ += rate * dt;
  state->left_ticks = Ticks(left_rad_);
  state->right_ticks = Ticks(right_rad_);
  state->yaw_rad = yaw_rad_;
  state->yaw_rate_rad_s = rate;
  return true;
}

void KinematicWorld::Command(const kobuki::WheelSpeeds& wheels) {
  std::lock_guard<std::mutex> lock(mutex_);
  wheels_ = wheels;
  ++commands_;
}

int KinematicWorld::commands() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return commands_;
}

std::uint16_t KinematicWorld::Ticks(double wheel_angle_rad) const {
  const double ticks_per_rad = options_.ticks_per_rev / (2.0 * M_PI);
  const auto ticks = static_cast<std::int64_t>(std::floor(wheel_angle_rad * ticks_per_rad));
  return static_cast<std::uint16_t>(ticks & 0xFFFF);
}

}  // namespace testbed::drivers
