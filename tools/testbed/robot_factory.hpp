// The one place that knows every backend: builds the robot a robot file describes
// (hal/robot_config.hpp) from the simulation (sim::MakeSimRobot), the drivers (Kobuki serial base,
// OpenNI2 camera, the Kobuki emulator in the loop) or the replay backend (testbed recordings,
// CARMEN logs). Everything above it
// (`testbed map`, `testbed record`) sees HAL devices and a scan source only.
//
// Backends compiled out (TESTBED_BUILD_SIM=OFF, no OpenNI2) are a clear error naming the robot
// file.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "hal/devices.hpp"
#include "hal/mapping_loop.hpp"
#include "hal/robot_config.hpp"

namespace testbed::cli {

class Robot {
 public:
  virtual ~Robot() = default;

  /// What the mapping loop reads: scans with odometry (depth devices converted, or a laser log).
  virtual hal::ScanSource& scans() = 0;
  /// The devices, for recording. Null camera and base for a CARMEN log (it holds scans, not
  /// frames); null gyro when the robot has none.
  virtual hal::DepthCamera* camera() = 0;
  virtual hal::Base* base() = 0;
  virtual hal::Gyro* gyro() = 0;
  /// The true base pose at a stamp, when the backend knows it (simulation, its recordings).
  virtual bool GroundTruthAt(std::int64_t stamp_ns, slam::Pose2* pose) const = 0;
  virtual bool knows_ground_truth() const = 0;
  /// The world's true occupancy now, rasterised in the scan's height band [band_min_z, band_max_z]
  /// (m above the floor) at `resolution` (m per cell): 0 free, 1 occupied, world frame (the ground
  /// truth poses' frame), the robot and walking people left out. False when the backend does not
  /// know its world (everything but the simulation); false with `*error` set when it fails.
  virtual bool GroundTruthGrid(double resolution, double band_min_z, double band_max_z,
                               slam::ProbabilityGrid* grid, std::string* error) = 0;
  /// The geometry the odometry and the scan conversion use (robot file, simulation, or recording).
  virtual const hal::RobotGeometry& geometry() const = 0;
  /// One line: which backends serve the devices ("simulation: scenarios/restaurant_loop.yaml").
  virtual std::string Description() const = 0;
  /// Device counters at the end of a run (frames, samples, drops), one line.
  virtual std::string Summary() const = 0;
  /// Notes worth telling the user before a run (e.g. geometry differing from the simulation's).
  virtual std::vector<std::string> Notes() const = 0;
  /// What `--bad-stamps auto` means here: kKeep for a CARMEN log (its stamps are the logger's and
  /// not always in order, e.g. intel-corrected.log steps back 4 times; the datasets README says not
  /// to rely on them), kError for devices and recordings, whose stamps are the sensors'.
  virtual hal::MappingOptions::BadStamps AutoBadStamps() const = 0;
  /// Asks the scan source for keyframes (hal::DeviceScanSource::RequestKeyframes); false when the
  /// robot has no camera frames (a CARMEN log).
  virtual bool RequestKeyframes(double distance_m, double angle_rad) = 0;
};

/// Builds the robot. Null with `*error` ("FILE:LINE: key 'K': ...", or the backend's message) when
/// a backend key is unknown or impossible, a backend is compiled out, or a device cannot be opened.
std::unique_ptr<Robot> MakeRobot(const hal::RobotConfig& config, std::string* error);

}  // namespace testbed::cli
