// PNG encodings of depth and color frames for people to look at (and tools to load): 16-bit depth
// in millimetres, a colorised depth image, and the RGB image. The bytes are returned, so the caller
// writes them atomically (hal::WriteFileAtomically).
#pragma once

#include <string>

#include "hal/sensor_data.hpp"

namespace testbed::sim {

/// 16-bit grayscale PNG: depth in millimetres (rounded), 0 = no measurement, clamped at 65535 mm
/// (the OpenNI convention). Returns false with `*error` if the frame is empty or inconsistent.
bool EncodeDepthPng16(const hal::DepthFrame& depth, std::string* png, std::string* error);

/// 8-bit RGB PNG of the depth mapped through the Turbo colormap, near (blue) to `max_depth_m`
/// (red); no measurement is black.
bool EncodeDepthColorizedPng(const hal::DepthFrame& depth, double max_depth_m, std::string* png,
                             std::string* error);

/// 8-bit RGB PNG of the color frame.
bool EncodeColorPng(const hal::ColorFrame& color, std::string* png, std::string* error);

}  // namespace testbed::sim
