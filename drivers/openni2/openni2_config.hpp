// The `camera: {backend: openni2, ...}` section of a robot file (robots/README.md), read by the
// OpenNI2 backend itself: uri, mode (WIDTHxHEIGHT@FPS), color, registration, read_timeout_ms.
#pragma once

#include <string>

#include "drivers/openni2/openni2_camera.hpp"
#include "hal/device_config.hpp"

namespace testbed::drivers {

/// Fills `options` from the section's keys. False with "FILE:LINE: key ..." in `*error` for an
/// unknown key or a bad value.
bool ReadOpenNI2Section(const hal::DeviceConfig& section, OpenNI2CameraOptions* options,
                        std::string* error);

}  // namespace testbed::drivers
