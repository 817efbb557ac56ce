// The robot the factory builds (tools/testbed/robot_factory.hpp) and the builders of its backends,
// one file each: backend_replay.cpp (recordings, CARMEN logs), backend_sim.cpp (the simulation,
// with its base or the Kobuki driver on the emulator), backend_openni2.cpp (the Xtion with a
// Kobuki base). Internal to the factory.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "drivers/kobuki/kobuki_base.hpp"
#include "hal/replay_devices.hpp"
#include "tools/testbed/robot_factory.hpp"
#ifdef TESTBED_HAVE_SIM
#include "sim/sim_devices.hpp"
#include "tools/testbed/sim_kobuki_loop.hpp"
#endif
#ifdef TESTBED_HAVE_OPENNI2
#include "drivers/openni2/openni2_camera.hpp"
#endif

namespace testbed::cli {

class RobotImpl : public Robot {
 public:
  hal::ScanSource& scans() override { return *source_; }
  hal::DepthCamera* camera() override { return camera_; }
  hal::Base* base() override { return base_; }
  hal::Gyro* gyro() override { return gyro_; }
  bool GroundTruthAt(std::int64_t stamp_ns, slam::Pose2* pose) const override {
    return ground_truth_ && ground_truth_(stamp_ns, pose);
  }
  bool knows_ground_truth() const override { return static_cast<bool>(ground_truth_); }
  bool GroundTruthGrid(double resolution, double band_min_z, double band_max_z,
                       slam::ProbabilityGrid* grid, std::string* error) override {
    return truth_grid_ && truth_grid_(resolution, band_min_z, band_max_z, grid, error);
  }
  const hal::RobotGeometry& geometry() const override { return geometry_; }
  std::string Description() const override { return description_; }
  std::string Summary() const override {
    std::string s = summary_ ? summary_() : "";
    // Encoder samples the odometry took as no wheel motion (OdometryOptions::max_wheel_speed).
    if (device_source && device_source->odometry().rejected_jumps() > 0)
      s += "; wheel jumps rejected " + std::to_string(device_source->odometry().rejected_jumps());
    return s;
  }
  std::vector<std::string> Notes() const override { return notes_; }
  bool RequestKeyframes(double distance_m, double angle_rad) override {
    if (!device_source) return false;
    device_source->RequestKeyframes(distance_m, angle_rad);
    return true;
  }
  hal::MappingOptions::BadStamps AutoBadStamps() const override {
    return carmen ? hal::MappingOptions::BadStamps::kKeep : hal::MappingOptions::BadStamps::kError;
  }

  // Owned parts, in construction order (destroyed in reverse: the scan source first, the simulation
  // last, so no device outlives what it reads).
#ifdef TESTBED_HAVE_SIM
  std::unique_ptr<sim::SimRobot> sim;
  bool sim_realtime = false;
  std::unique_ptr<SimKobukiLoop> kobuki_loop;
#endif
#ifdef TESTBED_HAVE_OPENNI2
  std::unique_ptr<drivers::OpenNI2Camera> openni2;
#endif
  std::unique_ptr<drivers::KobukiBase> kobuki;
  std::unique_ptr<hal::Gyro> kobuki_gyro;
  std::unique_ptr<hal::RecordingReplay> recording;
  std::unique_ptr<hal::CarmenScanSource> carmen;
  std::unique_ptr<hal::DeviceScanSource> device_source;

  hal::ScanSource* source_ = nullptr;
  hal::DepthCamera* camera_ = nullptr;
  hal::Base* base_ = nullptr;
  hal::Gyro* gyro_ = nullptr;
  hal::GroundTruthFn ground_truth_;
  std::function<bool(double, double, double, slam::ProbabilityGrid*, std::string*)> truth_grid_;
  hal::RobotGeometry geometry_;
  std::string description_;
  std::function<std::string()> summary_;
  std::vector<std::string> notes_;
};

/// "name value", for the devices' summaries.
inline std::string Stat(const char* name, long long v) {
  return std::string(name) + " " + std::to_string(v);
}

/// Every key of a device section must be one its backend knows: false with an error naming the
/// first when there is any (`why`: where that backend's settings are).
bool NoEntries(const hal::DeviceConfig& d, const std::string& why, std::string* error);

/// The builders, by camera backend: each sets the robot's devices (or its scan source), geometry,
/// description, summary and notes from the robot file, or returns false with `*error`.
bool BuildReplay(const hal::RobotConfig& c, RobotImpl* r, std::string* error);
bool BuildWithSimCamera(const hal::RobotConfig& c, RobotImpl* r, std::string* error);
bool BuildWithOpenNI2Camera(const hal::RobotConfig& c, RobotImpl* r, std::string* error);

}  // namespace testbed::cli
