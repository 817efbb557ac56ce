// An OpenNI2 depth camera (ASUS Xtion PRO LIVE, PrimeSense Carmine, Kinect through OpenNI2 drivers,
// `.oni` recordings, OpenNI2's `Dummy` device) as hal::DepthCamera. OpenNI2 types stay inside the
// .cpp: including this header needs no OpenNI2 include path.
//
// OpenNI2 is initialised by the first camera and deliberately never shut down (for the life of the
// process): its shutdown unloads the drivers while the Dummy driver's frame thread may still be
// running, which crashes (measured: 20 of 20 runs). Process exit releases it.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "hal/devices.hpp"

namespace testbed::drivers {

struct OpenNI2CameraOptions {
  /// Which device: "" any, "Dummy" (OpenNI2's test device), a path to an `.oni` recording, an
  /// OpenNI2 URI as enumerated (e.g. "1d27/0601@1/5"), or "serial:SERIAL" (opens each device until
  /// one has that serial number).
  std::string uri;
  int width =
      640;  ///< px, wanted resolution: 640x480 or 320x240; the closest supported mode is used
  int height = 480;          ///< px
  int fps = 30;              ///< Hz, wanted frame rate (30 at 640x480, 60 at 320x240 on an Xtion)
  bool color = true;         ///< also open the color stream (Read fills `color` when asked)
  bool registration = true;  ///< depth registered to color, when the device supports it
  double fallback_hfov_deg = 58.0;   ///< deg, used when the stream reports no field of view (Dummy)
  double fallback_vfov_deg = 45.0;   ///< deg, idem (Xtion PRO LIVE depth: 58 x 45 degrees)
  int read_timeout_ms = 500;         ///< ms, Read waits at most this for a frame, then kError
  int reconnect_interval_ms = 1000;  ///< ms between reopen attempts after a device error
  double max_clock_drift = 2e-4;     ///< device vs robot clock rate difference followed (200 ppm)
  int stop_settle_ms = 100;  ///< ms between stopping and destroying streams (Dummy driver's thread)
};

/// What was opened, for logs and tests.
struct OpenNI2CameraInfo {
  std::string uri;               ///< the device's URI
  std::string name;              ///< vendor and name
  std::string depth_mode;        ///< chosen depth mode, e.g. "320x240@30 (depth 1 mm)"
  std::string color_mode;        ///< chosen color mode, empty without color
  bool registered = false;       ///< depth registered to color
  bool mirrored = false;         ///< the device could not turn mirroring off
  bool fov_from_device = false;  ///< intrinsics from the stream's FOV (else the fallback FOV)
  bool is_file = false;          ///< an `.oni` recording (stamps are the recording's time)
  int fps = 0;                   ///< chosen depth frame rate
};

struct OpenNI2CameraStats {
  std::int64_t frames = 0;          ///< depth frames delivered
  std::int64_t frames_dropped = 0;  ///< frames missing from the timestamp sequence
  std::int64_t reconnects = 0;      ///< successful reopen after a device error
  std::int64_t timeouts = 0;        ///< reads that hit read_timeout_ms
};

class OpenNI2Camera : public hal::DepthCamera {
 public:
  ~OpenNI2Camera() override;
  hal::CameraIntrinsics Intrinsics() const override;
  /// Waits (up to read_timeout_ms) for the next depth frame; depth in metres (0: no measurement),
  /// stamp: the device's microsecond timestamp mapped to the robot clock. `color` (if not null and
  /// a color stream is open) gets the latest color frame. After a device error Read returns kError
  /// and the next calls try to reopen the device (at most every reconnect_interval_ms). A recording
  /// that has played its last frame returns kEndOfStream.
  hal::ReadStatus Read(hal::DepthFrame* depth, hal::ColorFrame* color) override;
  std::int64_t LastStampNs() const override;
  bool CanRetrieve() const override { return true; }
  hal::ReadStatus Retrieve(hal::DepthFrame* depth, hal::ColorFrame* color) override;
  std::string LastError() const override;

  const OpenNI2CameraInfo& info() const;
  OpenNI2CameraStats stats() const;

  class Impl;

 private:
  friend std::unique_ptr<OpenNI2Camera> MakeOpenNI2Camera(const OpenNI2CameraOptions&,
                                                          const hal::Clock*, std::string*);
  explicit OpenNI2Camera(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

/// Opens the camera. `clock`: the robot clock (must outlive the camera); null: the host's monotonic
/// clock. No device: null, and `*error` lists what OpenNI2 found (OpenNI::enumerateDevices).
std::unique_ptr<OpenNI2Camera> MakeOpenNI2Camera(const OpenNI2CameraOptions& options,
                                                 const hal::Clock* clock, std::string* error);

}  // namespace testbed::drivers
