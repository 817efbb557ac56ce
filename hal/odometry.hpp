// Wheel (and gyro) odometry of a differential base: 16-bit encoder counters -> wheel travel ->
// (delta_s, delta_theta) as in the paper, eq. (3)-(4), integrated with the midpoint rule, eq. (2),
// into the cumulative slam::OdometryReading the motion model consumes (only its differences matter,
// eq. (1)).
//
// With a gyro (on by default when samples arrive), delta_theta comes from the gyro instead of the
// wheels: the heading at an encoder stamp is the gyro's heading interpolated at that stamp, either
// the device's own integrated angle (Kobuki reports one) or the integral of its yaw rate
// (trapezoidal rule). Headings are differenced, so an encoder stamp that lies beyond the newest
// gyro sample (extrapolated with the last rate) costs no drift: the next difference corrects it.
#pragma once

#include <cstdint>
#include <deque>
#include <string>

#include "hal/sensor_data.hpp"
#include "slam/sensor_data.hpp"

namespace testbed::hal {

/// Wheel geometry and encoder resolution as the odometry believes them (the robot file's geometry).
struct WheelGeometry {
  double wheel_radius = 0.0825;  ///< m, of both driven wheels
  double track_width = 0.38;     ///< m, L: distance between the wheels' contact points, eq. (3)
  double ticks_per_revolution = 4096;  ///< encoder ticks per wheel revolution (Kobuki: 2578.33)
};

enum class GyroSource {
  kAuto,   ///< the device's angle when it reports one, else the integrated rate
  kRate,   ///< integrate yaw_rate
  kAngle,  ///< difference yaw_angle (samples without an angle are an error)
};

struct OdometryOptions {
  bool use_gyro = true;  ///< take delta_theta from the gyro when gyro samples arrive
  GyroSource gyro_source = GyroSource::kAuto;  ///< where the gyro heading comes from
  double gyro_scale = 1.0;  ///< calibration: true rate = scale * (measured - bias)
  double gyro_bias = 0.0;   ///< rad/s, calibration (see gyro_scale)
  /// s: a gap between gyro samples longer than this is a fault; headings fall back to the wheels
  /// over it rather than integrating a stale rate.
  double gyro_max_gap = 0.5;
  /// m/s: an encoder sample whose wheel moved faster than this since the sample before (and more
  /// than 5 cm) is a corrupt count no base makes (a bad packet, a counter reset): its wheel motion
  /// is taken as none, the gyro's turn still counts, and it is counted (rejected_jumps()).
  /// 5 m/s is over 3 times a fast indoor service robot (1.5 m/s) and 7 times the Kobuki's
  /// 0.7 m/s. 0: never.
  double max_wheel_speed = 5.0;
};

/// Checks geometry and options; empty when valid, else what is wrong (key named).
std::string ValidateOdometry(const WheelGeometry& geometry, const OdometryOptions& options);

bool ParseGyroSource(const std::string& text, GyroSource* source);
const char* GyroSourceName(GyroSource source);

/// Signed difference of two 16-bit wrapping counters, in (-32768, 32767]: the counter moved at most
/// half its range between two samples (a Kobuki at 50 Hz would need > 1000 wheel revolutions per
/// second).
inline int TickDelta(std::uint16_t previous, std::uint16_t current) {
  return static_cast<std::int16_t>(static_cast<std::uint16_t>(current - previous));
}

/// ns: WheelOdometry::Reading moves the pose to the scan's time only after an encoder interval up
/// to this long (5 Kobuki intervals); a longer one is a dropout, whose motion is not a rate.
constexpr std::int64_t kMaxScanTimeIntervalNs = 100'000'000;

class WheelOdometry {
 public:
  WheelOdometry(const WheelGeometry& geometry, const OdometryOptions& options);

  /// Feeds samples in stamp order per stream. Gyro samples should be fed up to (or beyond) the
  /// stamp of the encoder samples that follow; the mapping loop feeds all gyro samples up to a
  /// frame's stamp, then the encoder samples up to it. Returns false (and keeps the state) for a
  /// sample older than the last one of its stream, or a gyro sample without an angle under
  /// GyroSource::kAngle; see LastError().
  bool AddGyro(const GyroSample& sample);
  bool AddEncoders(const WheelEncoderSample& sample);

  /// The pose at `stamp_ns` (the scan's time), stamped so. Encoders sample at their own rate (a
  /// Kobuki's 50 Hz), so the last sample is up to one interval older or newer than a 30 Hz frame:
  /// 12 mm at 0.6 m/s, 0.9 deg in a 0.8 rad/s turn, and a different lag at every frame. Within
  /// one encoder interval of the last sample the pose moves along the last interval's motion (the
  /// same arc, in proportion to the time: back into it for an earlier stamp, on past it for a
  /// later one), its heading taken from the gyro where the gyro covers the stamp. Farther, or
  /// after an interval longer than kMaxScanTimeIntervalNs (a dropout), the last sample's pose.
  slam::OdometryReading Reading(std::int64_t stamp_ns) const;
  /// The pose at the last encoder sample, with that sample's stamp.
  slam::OdometryReading Latest() const { return {last_encoder_ns_, pose_}; }

  bool has_encoders() const { return has_encoders_; }
  /// Number of encoder intervals whose heading came from the gyro / from the wheels.
  long gyro_intervals() const { return gyro_intervals_; }
  long wheel_intervals() const { return wheel_intervals_; }
  /// Encoder samples whose wheel motion was rejected (OdometryOptions::max_wheel_speed).
  long rejected_jumps() const { return rejected_jumps_; }
  const std::string& LastError() const { return error_; }

 private:
  // Whether wheel steps of s_l and s_r metres in dt_ns are faster than max_wheel_speed.
  bool ImplausibleWheelStep(double s_l, double s_r, std::int64_t dt_ns) const;
  // Gyro heading (unwrapped, calibrated) at `stamp_ns` and its segment (headings of different
  // segments, separated by a gyro gap, are not comparable), if the gyro covers the stamp.
  bool GyroHeadingAt(std::int64_t stamp_ns, double* heading, int* segment) const;

  WheelGeometry geometry_;
  OdometryOptions options_;
  double metres_per_tick_ = 0.0;
  // Encoders.
  bool has_encoders_ = false;
  std::uint16_t last_left_ = 0, last_right_ = 0;
  std::int64_t last_encoder_ns_ = 0;
  slam::Pose2 pose_;
  // The encoder sample before the last: its stamp and pose (Reading's last interval).
  bool has_previous_ = false;
  std::int64_t previous_encoder_ns_ = 0;
  slam::Pose2 previous_pose_;
  // Gyro: recent (stamp, heading) knots of the integrated heading, oldest first.
  struct Knot {
    std::int64_t stamp_ns;
    double heading;  // rad, unwrapped
    double rate;     // rad/s, calibrated, at this knot
    int segment;     // incremented after every gap longer than gyro_max_gap
  };
  std::deque<Knot> knots_;
  double last_raw_angle_ = 0.0;
  bool heading_valid_ = false;  // the previous encoder stamp had a gyro heading
  long rejected_jumps_ = 0;
  double previous_heading_ = 0.0;  // gyro heading used at the previous encoder stamp
  int previous_segment_ = 0;
  long gyro_intervals_ = 0, wheel_intervals_ = 0;
  std::string error_;
};

}  // namespace testbed::hal
