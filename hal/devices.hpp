// The hardware abstraction layer's only virtual interfaces. A backend (simulation, OpenNI2 camera,
// Kobuki base, log replay) implements them; everything above (scan conversion, odometry, the RBPF)
// sees only these and the plain data of hal/sensor_data.hpp.
//
// Reading model (the same for every backend): the mapping loop blocks on DepthCamera::Read for the
// next frame, then drains the base's and the gyro's samples up to that frame's stamp. Reads never
// block longer than a frame period on a live device; a simulation advances its clock inside Read.
// A camera that can read in two phases (CanRetrieve) lets the loop consume a frame without its
// images, decide from the odometry at its stamp whether the filter uses it, and only then fetch
// them (Retrieve): a simulation renders only the frames the filter uses.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "hal/sensor_data.hpp"

namespace testbed::hal {

/// Result of a device read: ok, end of stream (a recording finished), or a device error.
enum class ReadStatus { kOk, kEndOfStream, kError };

/// The robot's clock (nanoseconds). Simulated time in the simulation, steady time on the robot.
class Clock {
 public:
  virtual ~Clock() = default;
  virtual std::int64_t NowNs() const = 0;
};

/// A depth camera with an optional registered color stream.
class DepthCamera {
 public:
  virtual ~DepthCamera() = default;
  virtual CameraIntrinsics Intrinsics() const = 0;
  /// Waits for the next frame. `color` may be null (color not wanted this frame). `depth` and
  /// `color` both null: consume the frame without producing images (its stamp: LastStampNs()).
  virtual ReadStatus Read(DepthFrame* depth, ColorFrame* color) = 0;
  /// Stamp (ns) of the frame the last successful Read consumed, with or without images; -1 when the
  /// backend does not report it (then callers must not rely on image-less reads).
  virtual std::int64_t LastStampNs() const { return -1; }
  /// True when the backend reports LastStampNs() and implements Retrieve.
  virtual bool CanRetrieve() const { return false; }
  /// The images of the frame the last Read consumed without them (both pointers null there),
  /// exactly as that Read would have produced them; `color` may be null. kError when there is no
  /// such frame (no Read yet, it produced images, a Retrieve already took them, the backend moved
  /// on) or the backend cannot (CanRetrieve() false).
  virtual ReadStatus Retrieve(DepthFrame* depth, ColorFrame* color) {
    (void)depth;
    (void)color;
    return ReadStatus::kError;
  }
  /// Human-readable description of the last error (empty if none).
  virtual std::string LastError() const = 0;
};

/// A differential-drive base: wheel encoders in, velocity commands out.
class Base {
 public:
  virtual ~Base() = default;
  /// Appends every encoder sample received since the last call and stamped at or before `until_ns`.
  virtual ReadStatus ReadEncoders(std::int64_t until_ns, std::vector<WheelEncoderSample>* out) = 0;
  virtual void SetVelocity(const VelocityCommand& command) = 0;
  virtual std::string LastError() const = 0;
};

/// A yaw gyro.
class Gyro {
 public:
  virtual ~Gyro() = default;
  /// Appends every sample received since the last call and stamped at or before `until_ns`.
  virtual ReadStatus Read(std::int64_t until_ns, std::vector<GyroSample>* out) = 0;
  virtual std::string LastError() const = 0;
};

}  // namespace testbed::hal
