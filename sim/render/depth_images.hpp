// Depth frames as images for people to look at (and tools to load): 16-bit depth in millimetres
// and a colorised depth image, as pixel rows; `testbed render` encodes them (hal/png_image.hpp).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "hal/sensor_data.hpp"

namespace testbed::sim {

/// Depth in millimetres (rounded), 0 = no measurement, clamped at 65535 mm (the OpenNI
/// convention), row-major from the top row. Returns false with `*error` if the frame is empty or
/// inconsistent.
bool DepthMillimetres(const hal::DepthFrame& depth, std::vector<std::uint16_t>* mm,
                      std::string* error);

/// 8-bit RGB (interleaved, row-major from the top row) of the depth mapped through the Turbo
/// colormap, near (blue) to `max_depth_m` (red); no measurement is black.
bool ColorizeDepth(const hal::DepthFrame& depth, double max_depth_m, std::vector<std::uint8_t>* rgb,
                   std::string* error);

}  // namespace testbed::sim
