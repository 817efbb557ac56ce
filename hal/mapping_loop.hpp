// The mapping loop, the same whatever the backend: scans with the odometry at their time go into
// the RBPF; out come the best particle's path and map, and the run's figures.
//
//   devices (camera, base, gyro) --DeviceScanSource--> (scan, odometry) --RunMapping--> RbpfSlam
//   CARMEN log ------------------CarmenScanSource-->
//
// DeviceScanSource follows the reading model of hal/devices.hpp: it blocks on the camera for the
// next frame, drains the gyro and the encoders up to the frame's stamp into WheelOdometry, converts
// the depth frame with DepthToScan and hands out the scan stamped at the frame.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hal/depth_to_scan.hpp"
#include "hal/devices.hpp"
#include "hal/odometry.hpp"
#include "hal/robot_config.hpp"
#include "slam/rbpf.hpp"

namespace testbed::hal {

/// A stream of scans, each with the odometry at its stamp.
class ScanSource {
 public:
  virtual ~ScanSource() = default;
  /// kOk with the next scan; kEndOfStream when the stream ended; kError (LastError() says why).
  virtual ReadStatus Next(slam::LaserScan* scan, slam::OdometryReading* odometry) = 0;
  virtual std::string LastError() const = 0;
  /// The true base pose at `stamp_ns` when the backend knows it (simulation, its recordings).
  virtual bool GroundTruthAt(std::int64_t /*stamp_ns*/, slam::Pose2* /*pose*/) const {
    return false;
  }
};

/// The true pose at a stamp, or false (a backend's ground truth, for DeviceScanSource).
using GroundTruthFn = std::function<bool(std::int64_t stamp_ns, slam::Pose2* pose)>;

class DeviceScanSource : public ScanSource {
 public:
  /// The devices must outlive the source; `gyro` may be null (no gyro). The converter is built for
  /// the camera's Intrinsics().
  DeviceScanSource(DepthCamera* camera, Base* base, Gyro* gyro, const RobotGeometry& geometry,
                   const DepthToScanOptions& scan, const OdometryOptions& odometry,
                   GroundTruthFn ground_truth = nullptr);
  ReadStatus Next(slam::LaserScan* scan, slam::OdometryReading* odometry) override;
  std::string LastError() const override { return error_; }
  bool GroundTruthAt(std::int64_t stamp_ns, slam::Pose2* pose) const override;

  struct Stats {
    std::int64_t frames = 0;                   ///< depth frames read
    std::int64_t frames_without_odometry = 0;  ///< skipped: no encoder sample yet
    std::int64_t encoder_samples = 0;
    std::int64_t gyro_samples = 0;
    long gyro_intervals = 0, wheel_intervals = 0;  ///< where delta_theta came from (WheelOdometry)
  };
  const Stats& stats() const { return stats_; }
  const WheelOdometry& odometry() const { return odometry_; }

 private:
  DepthCamera* camera_;
  Base* base_;
  Gyro* gyro_;
  std::unique_ptr<DepthToScan> converter_;
  DepthToScanOptions scan_options_;
  CameraMount mount_;
  WheelOdometry odometry_;
  GroundTruthFn ground_truth_;
  DepthFrame frame_;
  std::vector<WheelEncoderSample> encoders_;
  std::vector<GyroSample> gyros_;
  Stats stats_;
  std::string error_;
};

struct MappingOptions {
  std::uint64_t seed = 1;   ///< seeds the filter's random streams
  int threads = 2;          ///< filter worker threads (results do not depend on it)
  double duration_s = 0.0;  ///< s of sensor time to map (from the first scan); 0 = until the end
  /// Called after every scan with (scans read, scans processed, sensor seconds so far); may be
  /// null.
  std::function<void(long, int, double)> progress;
};

struct MappingResult {
  std::vector<slam::StampedPose> trajectory;  ///< best particle's path, one pose per processed scan
  std::vector<slam::StampedPose> odometry;    ///< odometry at the processed scans' stamps
  std::vector<slam::StampedPose> ground_truth;  ///< true poses at those stamps (empty if unknown)
  slam::ProbabilityGrid map;
  long scans_read = 0;
  int scans_processed = 0;
  int resamplings = 0;
  double final_n_eff = 0.0;
  double wall_seconds = 0.0;      ///< the loop, reading included
  double sensor_seconds = 0.0;    ///< first to last scan stamp
  std::vector<double> update_ms;  ///< wall ms of every filter update
  bool stopped = false;           ///< ended by should_stop or the duration, not the stream's end
};

/// Maps from `source` until it ends, `duration_s` of sensor time passed, or `should_stop` (may be
/// null; asked before every scan, e.g. whether Ctrl-C was pressed) returns true. Returns false with
/// `*error` on a source error (the result then holds what was mapped so far) or when the filter
/// throws.
bool RunMapping(ScanSource* source, const slam::RbpfOptions& slam_options,
                const MappingOptions& options, const std::function<bool()>& should_stop,
                MappingResult* result, std::string* error);

}  // namespace testbed::hal
