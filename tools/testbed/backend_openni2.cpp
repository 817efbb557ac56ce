// The OpenNI2 backend: the Xtion (or an .oni recording, or OpenNI2's Dummy device) with a real
// Kobuki base and its gyro.
#include <string>

#include "drivers/kobuki/kobuki_config.hpp"
#include "tools/testbed/robot_impl.hpp"
#ifdef TESTBED_HAVE_OPENNI2
#include "drivers/openni2/openni2_config.hpp"
#endif

namespace testbed::cli {
namespace {
using hal::Backend;
}  // namespace

// The Xtion through OpenNI2, with a real Kobuki base (and its gyro).
bool BuildWithOpenNI2Camera(const hal::RobotConfig& c, RobotImpl* r, std::string* error) {
#ifndef TESTBED_HAVE_OPENNI2
  (void)r;
  *error = c.camera.backend_entry.Where() +
           ": this testbed was built without OpenNI2 (install libopenni2-dev and reconfigure)";
  return false;
#else
  const Backend base = c.base.backend, gyro = c.gyro.backend;
  drivers::OpenNI2CameraOptions options;
  if (!drivers::ReadOpenNI2Section(c.camera, &options, error)) return false;
  if (base == Backend::kSim) {
    *error =
        c.base.backend_entry.Where() + ": a real camera with a simulated base cannot map one world";
    return false;
  }
  r->openni2 = drivers::MakeOpenNI2Camera(options, nullptr, error);
  if (!r->openni2) {
    *error = c.camera.backend_entry.Where() + ": " + *error;
    return false;
  }
  r->camera_ = r->openni2.get();
  r->description_ =
      "OpenNI2 camera " + r->openni2->info().name + " (" + r->openni2->info().depth_mode + ")";
  drivers::OpenNI2Camera* cam = r->openni2.get();
  r->summary_ = [cam]() {
    const auto s = cam->stats();
    return Stat("frames", s.frames) + ", " + Stat("dropped", s.frames_dropped) + ", " +
           Stat("reconnects", s.reconnects) + ", " + Stat("timeouts", s.timeouts);
  };
  if (base == Backend::kKobuki) {
    drivers::KobukiOptions options_k;
    bool emulator = false;
    if (!drivers::ReadKobukiSection(c.base, &options_k, &emulator, error)) return false;
    if (emulator) {
      *error = c.base.backend_entry.Where() + ": port: emulator needs a simulated camera";
      return false;
    }
    r->kobuki = drivers::MakeKobukiBase(options_k, nullptr, error);
    if (!r->kobuki) {
      *error = c.base.backend_entry.Where() + ": " + *error;
      return false;
    }
    r->base_ = r->kobuki.get();
    if (gyro == Backend::kKobuki) {
      r->kobuki_gyro = r->kobuki->MakeGyro();
      r->gyro_ = r->kobuki_gyro.get();
    }
    r->description_ += ", Kobuki base on " + options_k.port;
    drivers::KobukiBase* kobuki = r->kobuki.get();
    r->summary_ = [kobuki, camera_summary = r->summary_]() {
      const drivers::KobukiStats k = kobuki->Stats();
      return camera_summary() + "; Kobuki: " + Stat("packets", static_cast<long long>(k.packets)) +
             ", " + Stat("bad checksums", static_cast<long long>(k.bad_checksums)) + ", " +
             Stat("dropped samples", static_cast<long long>(k.dropped_samples));
    };
  }
  return true;
#endif
}

}  // namespace testbed::cli
