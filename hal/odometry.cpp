#include "hal/odometry.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace testbed::hal {

std::string ValidateOdometry(const WheelGeometry& g, const OdometryOptions& o) {
  if (!(g.wheel_radius > 0.0) || !std::isfinite(g.wheel_radius))
    return "wheel_radius must be a positive number of metres";
  if (!(g.track_width > 0.0) || !std::isfinite(g.track_width))
    return "track_width must be a positive number of metres";
  if (!(g.ticks_per_revolution > 0.0) || !std::isfinite(g.ticks_per_revolution))
    return "ticks_per_revolution must be positive";
  if (!(o.gyro_scale > 0.0) || !std::isfinite(o.gyro_scale)) return "gyro_scale must be positive";
  if (!std::isfinite(o.gyro_bias)) return "gyro_bias must be a finite number of rad/s";
  if (!(o.gyro_max_gap > 0.0)) return "gyro_max_gap must be a positive number of seconds";
  if (!(o.max_wheel_speed >= 0.0) || !std::isfinite(o.max_wheel_speed))
    return "max_wheel_speed must be a number of m/s >= 0 (0: no check)";
  return "";
}

bool ParseGyroSource(const std::string& text, GyroSource* source) {
  if (text == "auto") {
    *source = GyroSource::kAuto;
  } else if (text == "rate") {
    *source = GyroSource::kRate;
  } else if (text == "angle") {
    *source = GyroSource::kAngle;
  } else {
    return false;
  }
  return true;
}

const char* GyroSourceName(GyroSource source) {
  switch (source) {
    case GyroSource::kAuto:
      return "auto";
    case GyroSource::kRate:
      return "rate";
    case GyroSource::kAngle:
      return "angle";
  }
  return "?";
}

WheelOdometry::WheelOdometry(const WheelGeometry& geometry, const OdometryOptions& options)
    : geometry_(geometry),
      options_(options),
      metres_per_tick_(2.0 * M_PI * geometry.wheel_radius / geometry.ticks_per_revolution) {}

bool WheelOdometry::AddGyro(const GyroSample& s) {
  const bool use_angle = options_.gyro_source == GyroSource::kAngle ||
                         (options_.gyro_source == GyroSource::kAuto && s.has_angle);
  if (use_angle && !s.has_angle) {
    error_ = "gyro sample at " + std::to_string(s.stamp_ns) +
             " ns has no angle but the odometry's gyro_source is 'angle'";
    return false;
  }
  if (!knots_.empty() && s.stamp_ns < knots_.back().stamp_ns) {
    error_ = "gyro sample at " + std::to_string(s.stamp_ns) + " ns is older than the previous one";
    return false;
  }
  const double rate = options_.gyro_scale * (s.yaw_rate - options_.gyro_bias);
  Knot knot{s.stamp_ns, 0.0, rate, 0};
  if (!knots_.empty()) {
    const Knot& last = knots_.back();
    const double dt = (s.stamp_ns - last.stamp_ns) * 1e-9;
    knot.segment = last.segment;
    if (dt > options_.gyro_max_gap) {
      ++knot.segment;  // a gap: headings on either side are not comparable
    } else if (use_angle) {
      const double delta = slam::NormalizeAngle(s.yaw_angle - last_raw_angle_);
      knot.heading = last.heading + options_.gyro_scale * (delta - options_.gyro_bias * dt);
    } else {
      knot.heading = last.heading + 0.5 * (last.rate + rate) * dt;  // trapezoidal rule
    }
  }
  last_raw_angle_ = s.yaw_angle;
  knots_.push_back(knot);
  return true;
}

bool WheelOdometry::GyroHeadingAt(std::int64_t stamp_ns, double* heading, int* segment) const {
  if (knots_.empty() || stamp_ns < knots_.front().stamp_ns) return false;
  const Knot& last = knots_.back();
  if (stamp_ns >= last.stamp_ns) {
    const double dt = (stamp_ns - last.stamp_ns) * 1e-9;
    if (dt > options_.gyro_max_gap) return false;
    *heading = last.heading + last.rate * dt;  // extrapolated; the next difference corrects it
    *segment = last.segment;
    return true;
  }
  // Knots are few (pruned to the span since the last encoder sample): a linear scan from the back.
  size_t i = knots_.size() - 1;
  while (knots_[i - 1].stamp_ns > stamp_ns) --i;
  const Knot& a = knots_[i - 1];
  const Knot& b = knots_[i];
  if (a.segment != b.segment) return false;  // inside a gap
  const double f =
      static_cast<double>(stamp_ns - a.stamp_ns) / static_cast<double>(b.stamp_ns - a.stamp_ns);
  *heading = a.heading + f * (b.heading - a.heading);
  *segment = a.segment;
  return true;
}

bool WheelOdometry::ImplausibleWheelStep(double s_l, double s_r, std::int64_t dt_ns) const {
  if (!(options_.max_wheel_speed > 0.0)) return false;
  constexpr double kAlwaysPlausibleM = 0.05;  // a step this short passes whatever the stamps
  const double limit =
      std::max(kAlwaysPlausibleM, options_.max_wheel_speed * static_cast<double>(dt_ns) * 1e-9);
  return std::abs(s_l) > limit || std::abs(s_r) > limit;
}

bool WheelOdometry::AddEncoders(const WheelEncoderSample& s) {
  if (has_encoders_ && s.stamp_ns < last_encoder_ns_) {
    error_ =
        "encoder sample at " + std::to_string(s.stamp_ns) + " ns is older than the previous one";
    return false;
  }
  double heading = 0.0;
  int segment = 0;
  const bool gyro_here = options_.use_gyro && GyroHeadingAt(s.stamp_ns, &heading, &segment);
  if (has_encoders_) {
    has_previous_ = true;
    previous_encoder_ns_ = last_encoder_ns_;
    previous_pose_ = pose_;
    double s_l = TickDelta(last_left_, s.left_ticks) * metres_per_tick_;
    double s_r = TickDelta(last_right_, s.right_ticks) * metres_per_tick_;
    if (ImplausibleWheelStep(s_l, s_r, s.stamp_ns - last_encoder_ns_)) {
      ++rejected_jumps_;
      s_l = s_r = 0.0;  // no wheel motion; a gyro heading below still turns
    }
    const double delta_s = 0.5 * (s_l + s_r);                  // eq. (4)
    double delta_theta = (s_r - s_l) / geometry_.track_width;  // eq. (3)
    if (gyro_here && heading_valid_ && segment == previous_segment_) {
      delta_theta = heading - previous_heading_;  // the gyro supplies delta_theta directly
      ++gyro_intervals_;
    } else {
      ++wheel_intervals_;
    }
    const double mid = pose_.theta + 0.5 * delta_theta;  // eq. (2), midpoint integration
    pose_.x += delta_s * std::cos(mid);
    pose_.y += delta_s * std::sin(mid);
    pose_.theta = slam::NormalizeAngle(pose_.theta + delta_theta);
  }
  has_encoders_ = true;
  last_left_ = s.left_ticks;
  last_right_ = s.right_ticks;
  last_encoder_ns_ = s.stamp_ns;
  heading_valid_ = gyro_here;
  previous_heading_ = heading;
  previous_segment_ = segment;
  // Knots before the last one at or before this stamp are no longer needed.
  while (knots_.size() > 2 && knots_[1].stamp_ns <= s.stamp_ns) knots_.pop_front();
  return true;
}

slam::OdometryReading WheelOdometry::Reading(std::int64_t stamp_ns) const {
  const std::int64_t interval = last_encoder_ns_ - previous_encoder_ns_;
  const std::int64_t ahead = stamp_ns - last_encoder_ns_;
  if (!has_previous_ || ahead == 0 || interval <= 0 || interval > kMaxScanTimeIntervalNs ||
      std::abs(ahead) > interval) {
    return {stamp_ns, pose_};
  }
  // The last interval's wheel motion (delta_s, delta_theta of eq. (2)-(4)) for a fraction of it,
  // integrated by the same midpoint rule: from the last pose on (f > 0), or from the pose before
  // (f < 0, 1 + f of the interval).
  const slam::Pose2 step = slam::Between(previous_pose_, pose_);
  const double half = 0.5 * step.theta;
  const double delta_s = step.x * std::cos(half) + step.y * std::sin(half);
  const double f = static_cast<double>(ahead) / static_cast<double>(interval);
  const double part = f > 0.0 ? f : 1.0 + f;
  const slam::Pose2 partial{part * delta_s * std::cos(part * half),
                            part * delta_s * std::sin(part * half), part * step.theta};
  slam::Pose2 pose = slam::Compose(f > 0.0 ? pose_ : previous_pose_, partial);
  double heading = 0.0;
  int segment = 0;
  if (f > 0.0 && heading_valid_ && options_.use_gyro &&
      GyroHeadingAt(stamp_ns, &heading, &segment) && segment == previous_segment_) {
    // The gyro's turn since the last encoder sample (its knots reach the frame's stamp).
    pose.theta = slam::NormalizeAngle(pose_.theta + heading - previous_heading_);
  }
  return {stamp_ns, pose};
}

}  // namespace testbed::hal
