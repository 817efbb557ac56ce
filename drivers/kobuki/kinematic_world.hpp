// An ideal differential drive as a KobukiWorld: the wheels turn exactly at the commanded speeds (no
// slip, no acceleration limit), encoders are floor(wheel angle * ticks per radian). The emulator's
// world in the tests, and `testbed kobuki-emulator --world kinematic` (no simulation needed).
#pragma once

#include <cstdint>
#include <mutex>

#include "drivers/kobuki/kobuki_emulator.hpp"

namespace testbed::drivers {

struct KinematicWorldOptions {
  double wheel_radius_m = 0.035;  ///< m (Kobuki)
  double wheel_base_m = 0.230;    ///< m, distance between the wheels (Kobuki)
  double ticks_per_rev =
      2578.33;  ///< encoder ticks per wheel revolution (Kobuki, 2 pi / tick_to_rad)
  double start_wheel_angle_rad = 0;  ///< both wheels' angle at time 0 (e.g. near a counter wrap)
};

/// Thread-safe: the emulator's thread drives it, a test may inspect it.
class KinematicWorld : public KobukiWorld {
 public:
  explicit KinematicWorld(const KinematicWorldOptions& options = {});

  bool AdvanceTo(std::int64_t time_ns, KobukiWorldState* state) override;
  void Command(const kobuki::WheelSpeeds& wheels) override;

  /// Base control commands received so far.
  int commands() const;
  /// floor(angle * ticks per radian), modulo 2^16: what an encoder reports for a wheel angle.
  std::uint16_t Ticks(double wheel_angle_rad) const;

 private:
  const KinematicWorldOptions options_;
  mutable std::mutex mutex_;
  std::int64_t last_ns_ = 0;
  double left_rad_, right_rad_;  // wheel angles
  double yaw_rad_ = 0.0;
  kobuki::WheelSpeeds wheels_;
  int commands_ = 0;
};

}  // namespace testbed::drivers
