// Pure helpers of the OpenNI2 camera driver, free of OpenNI2 types so they are unit-testable
// without a device: choosing a video mode, intrinsics from the field of view, counting dropped
// frames.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "hal/sensor_data.hpp"

namespace testbed::drivers {

/// A video mode as a device lists it. `pixel_format` is OpenNI2's numeric code (100: depth 1 mm,
/// 101: depth 100 um, 200: RGB888, ...).
struct VideoModeSpec {
  int width = 0;
  int height = 0;
  int fps = 0;
  int pixel_format = 0;
};

std::string Describe(const VideoModeSpec& mode);  ///< e.g. "320x240@30 (depth 1 mm)"

/// Index in `modes` of the mode closest to `wanted` among those whose pixel format is in `formats`
/// (earlier formats preferred on ties): first the resolution (log-ratio distance of width and
/// height), then the frame rate (log ratio). -1 when no mode has an accepted format.
int ChooseVideoMode(const std::vector<VideoModeSpec>& modes, const VideoModeSpec& wanted,
                    const std::vector<int>& formats);

/// Pinhole intrinsics of a `width` x `height` image with the given fields of view (radians, full
/// angle): f = (size / 2) / tan(fov / 2), principal point at the image centre ((size - 1) / 2, as
/// the simulated camera).
hal::CameraIntrinsics IntrinsicsFromFov(int width, int height, double hfov_rad, double vfov_rad);

/// Frames missing between two consecutive timestamps (us) of a stream at `fps`: a gap of k periods
/// means k - 1 dropped frames; jitter below half a period is not a drop. 0 for a non-positive gap.
int DroppedFramesBetween(std::uint64_t previous_us, std::uint64_t current_us, int fps);

}  // namespace testbed::drivers
