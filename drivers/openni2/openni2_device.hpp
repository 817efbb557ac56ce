// Helpers on OpenNI2's own types for the camera driver (drivers/openni2/openni2_camera.cpp):
// internal, the one place besides the driver that includes OpenNI.h.
#pragma once

#include <OpenNI.h>

#include <string>
#include <vector>

#include "drivers/openni2/openni2_modes.hpp"

namespace testbed::drivers {

/// OpenNI2's last extended error, or "no details".
std::string ExtendedError();
/// "OpenNI2 found N device(s): URI (vendor name), ...": what a user needs when the camera is not
/// there.
std::string DescribeDevices();
/// Chooses (ChooseVideoMode) and sets a stream's mode among `formats`; `*used` is the mode in
/// effect. Devices that cannot change mode (the Dummy) are fine when the current mode is the
/// chosen one. False with `*error` ("openni2: ...").
bool ApplyMode(openni::VideoStream* stream, const VideoModeSpec& wanted,
               const std::vector<int>& formats, const char* what, VideoModeSpec* used,
               std::string* error);

}  // namespace testbed::drivers
