// Robot files (`robots/*.yaml`): which backend serves each device, the robot's geometry, the scan
// conversion, odometry and SLAM options. One file picks simulation, real hardware or a recording;
// the mapping code is the same for all.
//
//   name: my-robot                     # free text
//   geometry:                          # all of wheel_radius, track_width, ticks_per_revolution
//     wheel_radius: 0.035              #   and camera.z, or none: then the backend must know it
//     track_width: 0.23                #   (simulation, recording); given, it is what the odometry
//     ticks_per_revolution: 2578.33    #   believes (a recording's is overridden); metres
//     camera: {x: 0.1, y: 0.0, z: 0.45, roll: 0.0, pitch: 0.0, yaw: 0.0}   # m, rad; x y roll
//                                      #   pitch yaw default to 0
//   camera: {backend: sim | openni2 | replay, ...backend keys}
//   base:   {backend: sim | kobuki | replay, ...backend keys}
//   gyro:   {backend: sim | kobuki | replay | none, ...backend keys}
//   sim:    {...}                      # the simulation backend's section (sim/sim_config.hpp)
//   replay: {file: PATH, format: auto | recording | carmen, ground_truth: PATH,
//            flaser_max_range: 80}
//   scan:   {mode: band | row, beams, range_min, range_max, scan_height, band_min_z, band_max_z,
//            band_row_step, surface_window}  # hal::DepthToScanOptions
//   odometry: {use_gyro, gyro_source: auto | rate | angle, gyro_scale, gyro_bias, gyro_max_gap}
//   slam:     {profile: depth-camera, particles: 30, ...}  # a named profile
//             (slam/rbpf_profiles.hpp) and any slam::RbpfOptions key on top (hal/options_text.hpp)
//
// Keys a backend understands are not known here (hal does not see the backends): they are kept as
// entries with their file and line (the `sim` section as its YAML node), and the backend factory
// (tools/testbed/robot_factory.cpp) rejects the ones it does not know. Everything else unknown,
// duplicated, missing or impossible is an error "FILE:LINE: key 'section.key': what was expected".
// Relative paths in a file are relative to the file's folder; in a `--set` override, to the working
// directory (`--set sim.scene=`, `sim.scenario=`, `sim.profile=` too).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "hal/carmen_stream.hpp"
#include "hal/config_entry.hpp"
#include "hal/depth_to_scan.hpp"
#include "hal/device_config.hpp"
#include "hal/odometry.hpp"
#include "hal/robot_geometry.hpp"
#include "slam/rbpf_options.hpp"

namespace testbed::hal {

struct SimSection;  // hal/sim_section.hpp

enum class ReplayFormat { kAuto, kRecording, kCarmen };

struct ReplayConfig {
  ConfigEntry file;  ///< the recording or CARMEN log (file.Path())
  ReplayFormat format =
      ReplayFormat::kAuto;  ///< auto: a testbed recording by its magic, else CARMEN
  /// Optional trajectory file (`t x y theta`, hal/trajectory_io.hpp) of the true poses of a CARMEN
  /// log's scans (e.g. the groundtruth.txt of `testbed corrupt`): the run then reports the ATE.
  ConfigEntry ground_truth;
  /// m: a CARMEN log's FLASER ranges at or above this are no return (hal::CarmenReadOptions).
  double flaser_max_range = CarmenReadOptions{}.flaser_max_range;
};

struct RobotConfig {
  std::string path;  ///< the robot file
  std::string name;
  bool has_geometry = false;  ///< the file gave a geometry section
  RobotGeometry geometry;
  DeviceConfig camera, base, gyro;
  /// The `sim:` section as written (with `--set sim.a.b=v` applied), for the simulation backend's
  /// own parser (hal/sim_section.hpp; null and has_sim false when absent). `sim_base_dir` anchors
  /// its relative paths.
  bool has_sim = false;
  std::shared_ptr<SimSection> sim;
  std::string sim_base_dir;
  ReplayConfig replay;
  DepthToScanOptions scan;
  OdometryOptions odometry;
  slam::RbpfOptions slam;
};

/// Parses robot-file text. `path` names the file in messages and anchors relative paths.
/// `overrides` are "section.key=value" strings applied on top of the file ("key=value" without a
/// section is a `slam` key, as for `testbed replay --set`). Returns false with `*error` on any
/// problem.
bool ParseRobotConfig(const std::string& text, const std::string& path,
                      const std::vector<std::string>& overrides, RobotConfig* out,
                      std::string* error);

/// Reads and parses the robot file at `path`.
bool LoadRobotConfig(const std::string& path, const std::vector<std::string>& overrides,
                     RobotConfig* out, std::string* error);

}  // namespace testbed::hal
