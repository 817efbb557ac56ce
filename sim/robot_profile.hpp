// A robot profile: the nominal drive geometry and encoder resolution of a differential base, as the
// base's firmware and the odometry believe them. Profiles are data files (models/profiles/*.yaml);
// the simulation builds the physical robot from the profile (optionally mis-sized, see
// SimErrorOptions) so that one robot model serves every profile.
#pragma once

#include <string>

#include "hal/odometry.hpp"

namespace testbed::sim {

/// Nominal drive geometry. Defaults are the project's default restaurant robot
/// (models/profiles/default.yaml); models/profiles/kobuki.yaml holds the Kobuki-like profile.
struct RobotProfile {
  std::string name = "default";
  double wheel_radius_m = 0.0825;  ///< m, driven wheel radius
  double track_width_m = 0.38;     ///< m, distance L between the two wheel contact points
  double ticks_per_rev =
      4096.0;  ///< encoder ticks per wheel revolution (may be fractional: Kobuki)
  double max_wheel_speed = 12.0;   ///< rad/s, wheel velocity actuator limit (|omega|)
  double max_linear_accel = 0.8;   ///< m/s^2, the base controller's command ramp
  double max_angular_accel = 3.0;  ///< rad/s^2, the base controller's command ramp
};

/// Reads a profile YAML (keys: name, wheel_radius_m, track_width_m, ticks_per_rev, max_wheel_speed,
/// max_linear_accel, max_angular_accel; all but name optional, defaulting to RobotProfile{}).
/// Unknown keys and impossible values (non-positive sizes) are errors naming the file and key.
bool LoadRobotProfile(const std::string& path, RobotProfile* out, std::string* error);

/// The profile's geometry as hal's odometry takes it (the one conversion).
inline hal::WheelGeometry WheelGeometryOf(const RobotProfile& p) {
  return {p.wheel_radius_m, p.track_width_m, p.ticks_per_rev};
}

}  // namespace testbed::sim
