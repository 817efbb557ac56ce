// The `base: {backend: kobuki, ...}` section of a robot file (robots/README.md), read by the
// Kobuki backend itself: port (a serial device, or `emulator`), baud, connect_timeout_ms,
// data_timeout_ms.
#pragma once

#include <string>

#include "drivers/kobuki/kobuki_base.hpp"
#include "hal/device_config.hpp"

namespace testbed::drivers {

/// Fills `options` from the section's keys; `*emulator` is true for `port: emulator` (the Kobuki
/// emulator on a pseudo-terminal, fed by the simulation). False with "FILE:LINE: key ..." in
/// `*error` for an unknown key, a bad value or a missing port.
bool ReadKobukiSection(const hal::DeviceConfig& section, KobukiOptions* options, bool* emulator,
                       std::string* error);

}  // namespace testbed::drivers
