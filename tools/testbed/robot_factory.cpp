#include "tools/testbed/robot_factory.hpp"

#include <string>

#include "tools/testbed/robot_impl.hpp"

namespace testbed::cli {
namespace {

using hal::Backend;

// The builders by camera backend (the camera decides which devices can go with it).
struct CameraBackend {
  Backend backend;
  bool (*build)(const hal::RobotConfig&, RobotImpl*, std::string*);
};
constexpr CameraBackend kCameraBackends[] = {
    {Backend::kReplay, BuildReplay},
    {Backend::kSim, BuildWithSimCamera},
    {Backend::kOpenNi2, BuildWithOpenNI2Camera},
};

}  // namespace

bool NoEntries(const hal::DeviceConfig& d, const std::string& why, std::string* error) {
  if (d.entries.empty()) return true;
  return hal::FailAt(
      d.entries.front(),
      "unknown key for the " + std::string(hal::BackendName(d.backend)) + " backend (" + why + ")",
      error);
}

std::unique_ptr<Robot> MakeRobot(const hal::RobotConfig& c, std::string* error) {
  auto r = std::make_unique<RobotImpl>();
  const Backend camera = c.camera.backend;
  if (!c.has_geometry && camera != Backend::kSim && camera != Backend::kReplay) {
    *error = c.path +
             ": missing the geometry section: a real robot's wheel radius, track width, ticks "
             "per revolution and camera height cannot be guessed";
    return nullptr;
  }
  r->geometry_ = c.geometry;
  for (const CameraBackend& b : kCameraBackends) {
    if (b.backend == camera && !b.build(c, r.get(), error)) return nullptr;
  }
  if (r->source_) return r;  // a CARMEN log: scans, not devices
  if (!r->camera_ || !r->base_) {
    *error = c.path + ": no backend combination serves both the camera and the base";
    return nullptr;
  }
  r->device_source = std::make_unique<hal::DeviceScanSource>(
      r->camera_, r->base_, r->gyro_, r->geometry_, c.scan, c.odometry,
      slam::RbpfSlam::GateFor(c.slam), r->ground_truth_);
  r->source_ = r->device_source.get();
  return r;
}

}  // namespace testbed::cli
