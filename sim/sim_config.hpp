// Reading SimRobotOptions from YAML: the simulation section of a robot file (robots/*.yaml), so the
// robot-file factory (tools/testbed) delegates it here and unknown keys are caught where they are
// known.
#pragma once

#include <string>

#include "sim/sim_devices.hpp"

namespace YAML {
class Node;  // yaml-cpp's; only sim/sim_config.cpp and its callers' .cpp files include it
}  // namespace YAML

namespace testbed::sim {

/// Reads a mapping into `*out` (fields absent from the mapping keep their value in *out). Keys:
///   scene, scenario, profile      paths, resolved against `base_dir` (the robot file's folder)
///   seed (integer), realtime (true/false), wheel_friction (number; < 0: the MJCF's)
///   errors: ideal | realistic | harsh (sim/error_presets.hpp; absent: realistic), applied to
///             the encoders, gyro and depth noise before the sections below override fields
///   camera:   camera_name, width, height, rate_hz, render, depth_noise, band_rows, height_m,
///             pitch_deg,
///             noise: {the DepthNoiseOptions fields by name, e.g. max_range_m, random_dropout}
///   encoders: rate_hz, left_radius_scale, right_radius_scale, track_scale, tick_noise_fraction
///   gyro:     rate_hz, noise_density, initial_bias, bias_walk, scale_error, integrate_angle
/// (meanings and units: SimRobotOptions, SimCameraOptions, EncoderOptions, GyroOptions).
/// Unknown keys and unreadable or impossible values are errors "FILE:LINE: key 'sim.camera.width':
/// ..." (config/yaml_fields.hpp).
bool ParseSimRobotOptions(const YAML::Node& node, const std::string& file,
                          const std::string& base_dir, SimRobotOptions* out, std::string* error);

}  // namespace testbed::sim
