// Which backend serves a device, and the keys of its robot-file section that only that backend
// understands (hal/robot_config.hpp reads the file; drivers/ and sim/ read their own keys from
// here). Device-level: no YAML, so a driver does not depend on the robot-file reader.
#pragma once

#include <vector>

#include "hal/config_entry.hpp"

namespace testbed::hal {

enum class Backend { kNone, kSim, kOpenNi2, kKobuki, kReplay };
/// "none", "sim", "openni2", "kobuki" or "replay", as a robot file names the backend.
const char* BackendName(Backend backend);

/// A device's backend and the keys only that backend understands.
struct DeviceConfig {
  Backend backend = Backend::kNone;
  ConfigEntry backend_entry;         ///< where the backend was named
  std::vector<ConfigEntry> entries;  ///< the section's other keys, in file order
};

}  // namespace testbed::hal
