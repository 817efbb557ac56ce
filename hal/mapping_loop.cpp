#include "hal/mapping_loop.hpp"

// DeviceScanSource (hal/mapping_loop.hpp); the loop itself is hal/run_mapping.cpp.
#include <algorithm>
#include <cmath>

namespace testbed::hal {

DeviceScanSource::DeviceScanSource(DepthCamera* camera, Base* base, Gyro* gyro,
                                   const RobotGeometry& geometry, const DepthToScanOptions& scan,
                                   const OdometryOptions& odometry,
                                   std::optional<slam::UpdateGate> filter_gate,
                                   GroundTruthFn ground_truth)
    : camera_(camera),
      base_(base),
      gyro_(gyro),
      scan_options_(scan),
      mount_(geometry.camera),
      odometry_(geometry.wheels, odometry),
      ground_truth_(std::move(ground_truth)) {
  if (filter_gate && !filter_gate->every_scan()) {
    mirror_.enabled = true;
    mirror_.two_phase = camera_->CanRetrieve();
    mirror_.gate = *filter_gate;
  }
}

void DeviceScanSource::RequestKeyframes(double distance_m, double angle_rad) {
  keyframes_.enabled = true;
  keyframes_.distance_m = distance_m;
  keyframes_.angle_rad = angle_rad;
}

bool DeviceScanSource::KeyframeDue() const {
  const KeyframeRequest& k = keyframes_;
  if (!k.enabled) return false;
  if (!k.last) return true;
  const slam::Pose2 moved = slam::Between(*k.last, k.latest);
  return std::hypot(moved.x, moved.y) >= k.distance_m || std::abs(moved.theta) >= k.angle_rad;
}

ReadStatus DeviceScanSource::ReadFrame(bool image, bool color) {
  const ReadStatus status =
      camera_->Read(image ? &frame_ : nullptr, image && color ? &color_ : nullptr);
  if (status == ReadStatus::kError) {
    error_ = "camera: " + camera_->LastError();
    return status;
  }
  if (status == ReadStatus::kEndOfStream) return status;
  ++stats_.frames;
  if (!image) {
    frame_.stamp_ns = camera_->LastStampNs();
    frame_.depth_m.clear();
  }
  return ReadStatus::kOk;
}

void DeviceScanSource::SkipImage() {
  ++frames_without_image_;
  ++stats_.images_skipped;
}

ReadStatus DeviceScanSource::RetrieveFrame(bool color) {
  const std::int64_t stamp = frame_.stamp_ns;
  if (camera_->Retrieve(&frame_, color ? &color_ : nullptr) != ReadStatus::kOk) {
    error_ = "camera: " + camera_->LastError();
    return ReadStatus::kError;
  }
  if (frame_.stamp_ns != stamp) {
    error_ = "camera: the images retrieved are stamped " + std::to_string(frame_.stamp_ns) +
             " ns, the frame read " + std::to_string(stamp) + " ns";
    return ReadStatus::kError;
  }
  return ReadStatus::kOk;
}

ReadStatus DeviceScanSource::DrainOdometry() {
  // Gyro first: the odometry interpolates the gyro heading at the encoder stamps.
  if (gyro_) {
    gyros_.clear();
    if (gyro_->Read(frame_.stamp_ns, &gyros_) == ReadStatus::kError) {
      error_ = "gyro: " + gyro_->LastError();
      return ReadStatus::kError;
    }
    for (const GyroSample& g : gyros_) {
      if (!odometry_.AddGyro(g)) {
        error_ = "gyro: " + odometry_.LastError();
        return ReadStatus::kError;
      }
    }
    stats_.gyro_samples += static_cast<std::int64_t>(gyros_.size());
  }
  encoders_.clear();
  if (base_->ReadEncoders(frame_.stamp_ns, &encoders_) == ReadStatus::kError) {
    error_ = "base: " + base_->LastError();
    return ReadStatus::kError;
  }
  for (const WheelEncoderSample& e : encoders_) {
    if (!odometry_.AddEncoders(e)) {
      error_ = "base: " + odometry_.LastError();
      return ReadStatus::kError;
    }
  }
  stats_.encoder_samples += static_cast<std::int64_t>(encoders_.size());
  stats_.gyro_intervals = odometry_.gyro_intervals();
  stats_.wheel_intervals = odometry_.wheel_intervals();
  return ReadStatus::kOk;
}

ReadStatus DeviceScanSource::Next(ScanReading* reading) {
  for (;;) {
    // Two phases (the images after the gate's verdict), else the images at once. The keyframe
    // test reads the last reading's odometry, so it gives the same answer before or after the read.
    const bool two_phase = mirror_.two_phase;
    const bool color = KeyframeDue();
    if (const ReadStatus status = ReadFrame(!two_phase, color); status != ReadStatus::kOk) {
      return status;
    }
    if (DrainOdometry() == ReadStatus::kError) return ReadStatus::kError;
    if (!odometry_.has_encoders()) {
      ++stats_.frames_without_odometry;  // the motion model needs a first odometry reading
      if (two_phase) SkipImage();
      continue;
    }
    reading->odometry = odometry_.Reading(frame_.stamp_ns);
    // By the filter, as far as the source can tell (without a gate: every scan).
    const bool processed = !mirror_.enabled || mirror_.gate.Accept(reading->odometry.pose);
    const bool image = !two_phase || processed;
    if (!image) SkipImage();
    if (two_phase && processed && RetrieveFrame(color) != ReadStatus::kOk) {
      return ReadStatus::kError;
    }
    keyframes_.latest = reading->odometry.pose;
    reading->keyframe_depth.reset();
    reading->keyframe_color.reset();
    if (color && processed) {  // a keyframe: the filter's path will hold this stamp
      reading->keyframe_depth = std::make_shared<const DepthFrame>(frame_);
      reading->keyframe_color = std::make_shared<const ColorFrame>(std::move(color_));
      color_ = ColorFrame{};
      keyframes_.last = reading->odometry.pose;
      ++stats_.keyframes;
    }
    reading->ground_truth.reset();
    slam::Pose2 truth;
    if (ground_truth_ && ground_truth_(frame_.stamp_ns, &truth)) reading->ground_truth = truth;
    reading->without_image = !image;
    reading->frames_without_image = frames_without_image_;
    frames_without_image_ = 0;
    slam::LaserScan* scan = &reading->scan;
    if (!image) {  // the filter skips this scan (proved by the mirror): no ranges needed
      *scan = slam::LaserScan{};
      scan->stamp_ns = frame_.stamp_ns;
      return ReadStatus::kOk;
    }
    if (!converter_) {
      const CameraIntrinsics k = camera_->Intrinsics();
      if (k.width < 2 || k.height < 1 || !(k.fx > 0) || !(k.fy > 0)) {
        error_ = "camera: impossible intrinsics " + std::to_string(k.width) + "x" +
                 std::to_string(k.height);
        return ReadStatus::kError;
      }
      converter_ = std::make_unique<DepthToScan>(scan_options_, mount_, k);
    }
    std::string why;
    if (!converter_->Convert(frame_, scan, &why)) {
      error_ = "camera: " + why;
      return ReadStatus::kError;
    }
    return ReadStatus::kOk;
  }
}

}  // namespace testbed::hal
