// The mapping loop, the same whatever the backend: scans with the odometry at their time go into
// the RBPF; out come the best particle's path and map, and the run's figures.
//
//   devices (camera, base, gyro) --DeviceScanSource--> (scan, odometry) --RunMapping--> RbpfSlam
//   CARMEN log ------------------CarmenScanSource-->
//
// DeviceScanSource follows the reading model of hal/devices.hpp: it blocks on the camera for the
// next frame, drains the gyro and the encoders up to the frame's stamp into WheelOdometry, converts
// the depth frame with DepthToScan and hands out the scan stamped at the frame.
//
// Frames the filter will not use (RbpfSlam::AddScan skips scans until the robot moved linear_update
// or turned angular_update) are read without their images when the source was given the filter's
// gate (RbpfSlam::GateFor) and the camera reads in two phases (DepthCamera::CanRetrieve): the
// source consumes each frame without images, runs its copy of that slam::UpdateGate on the
// odometry at the frame's stamp, and fetches the images (DepthCamera::Retrieve) only of the frames
// the gate accepts. The others are handed out as scans without ranges (ScanReading::without_image),
// which the filter's own gate skips as it would have skipped them with ranges: a gated run and one
// that reads every image update at the same frames and give the same results.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "hal/depth_to_scan.hpp"
#include "hal/devices.hpp"
#include "hal/odometry.hpp"
#include "hal/robot_geometry.hpp"
#include "slam/rbpf.hpp"
#include "slam/update_gate.hpp"

namespace testbed::hal {

/// One scan of a ScanSource and what the source knows at its stamp.
struct ScanReading {
  slam::LaserScan scan;
  slam::OdometryReading odometry;  ///< the odometry at scan.stamp_ns
  /// The true base pose at scan.stamp_ns (world frame), when the backend knows it (simulation,
  /// its recordings, a CARMEN log given a ground truth); evaluation only, never the filter's.
  std::optional<slam::Pose2> ground_truth;
  /// Read without its image, so without ranges: the source proved the filter skips it.
  bool without_image = false;
  /// Frames read without their image on the way to this reading, itself included.
  int frames_without_image = 0;
  /// A keyframe for place recognition (DeviceScanSource::RequestKeyframes): the frame's full depth
  /// image and its registered color, on a reading the filter will process; else both null.
  std::shared_ptr<const DepthFrame> keyframe_depth;
  std::shared_ptr<const ColorFrame> keyframe_color;
};

/// A stream of scans, each with the odometry at its stamp.
class ScanSource {
 public:
  virtual ~ScanSource() = default;
  /// kOk with the next reading; kEndOfStream when the stream ended; kError (LastError() says why).
  virtual ReadStatus Next(ScanReading* reading) = 0;
  virtual std::string LastError() const = 0;
};

/// The true pose at a stamp, or false (a backend's ground truth, for DeviceScanSource).
using GroundTruthFn = std::function<bool(std::int64_t stamp_ns, slam::Pose2* pose)>;

class DeviceScanSource : public ScanSource {
 public:
  /// The devices must outlive the source; `gyro` may be null (no gyro). The converter is built for
  /// the camera's Intrinsics(). `filter_gate`: the filter's update gate (RbpfSlam::GateFor its
  /// options), to read the frames it will skip without their images; none: every image is read.
  DeviceScanSource(DepthCamera* camera, Base* base, Gyro* gyro, const RobotGeometry& geometry,
                   const DepthToScanOptions& scan, const OdometryOptions& odometry,
                   std::optional<slam::UpdateGate> filter_gate = std::nullopt,
                   GroundTruthFn ground_truth = nullptr);
  ReadStatus Next(ScanReading* reading) override;
  std::string LastError() const override { return error_; }

  /// Also read the color image, and hand out the frame's images (ScanReading::keyframe_*), on the
  /// first frame the filter processes after the odometry moved `distance_m` (m) or turned
  /// `angle_rad` (rad) from the last keyframe's (the first processed frame is one). A camera
  /// without a color stream gives keyframes with an empty color image.
  void RequestKeyframes(double distance_m, double angle_rad);

  struct Stats {
    std::int64_t frames = 0;                   ///< depth frames read
    std::int64_t frames_without_odometry = 0;  ///< skipped: no encoder sample yet
    std::int64_t encoder_samples = 0;
    std::int64_t gyro_samples = 0;
    long gyro_intervals = 0, wheel_intervals = 0;  ///< where delta_theta came from (WheelOdometry)
    std::int64_t images_skipped = 0;  ///< frames read without image (the filter skips them)
    std::int64_t keyframes = 0;       ///< readings handed out with keyframe images
  };
  const Stats& stats() const { return stats_; }
  const WheelOdometry& odometry() const { return odometry_; }

 private:
  // RbpfSlam::AddScan's update policy (the same slam::UpdateGate) over the scans handed out.
  struct UpdateMirror {
    bool enabled = false;    // a filter gate with distances (not every scan)
    bool two_phase = false;  // and a camera that reads in two phases: images of accepted frames
    slam::UpdateGate gate{0.0, 0.0, true};
  };
  bool KeyframeDue() const;
  // Reads the next frame: with its images (`color` too, when asked), or without any.
  ReadStatus ReadFrame(bool image, bool color);
  // The images of the frame ReadFrame(false, ...) consumed.
  ReadStatus RetrieveFrame(bool color);
  void SkipImage();  // the frame is handed on (or dropped) without its images
  ReadStatus DrainOdometry();

  DepthCamera* camera_;
  Base* base_;
  Gyro* gyro_;
  std::unique_ptr<DepthToScan> converter_;
  DepthToScanOptions scan_options_;
  CameraMount mount_;
  WheelOdometry odometry_;
  GroundTruthFn ground_truth_;
  DepthFrame frame_;
  UpdateMirror mirror_;
  struct KeyframeRequest {
    bool enabled = false;
    double distance_m = 0.0, angle_rad = 0.0;
    std::optional<slam::Pose2> last;  // odometry at the last keyframe
    slam::Pose2 latest;               // odometry of the last reading handed out
  } keyframes_;
  ColorFrame color_;
  int frames_without_image_ = 0;  // since the last reading handed out
  std::vector<WheelEncoderSample> encoders_;
  std::vector<GyroSample> gyros_;
  Stats stats_;
  std::string error_;
};

class LiveMapping;

struct MappingOptions {
  std::uint64_t seed = 1;   ///< seeds the filter's random streams
  int threads = 2;          ///< filter worker threads (results do not depend on it)
  double duration_s = 0.0;  ///< s of sensor time to map (from the first scan); 0 = until the end
  /// Called after every scan with (scans read, scans processed, sensor seconds so far); may be
  /// null.
  std::function<void(long, int, double)> progress;
  /// A scan whose stamp is not after the previous scan's, or more than max_stamp_gap_s after it,
  /// is implausible (a clock reset, a corrupt log line): the run stops with an error naming the
  /// scan (kError), the scan is dropped and counted (kDrop, MappingResult::stamps_dropped), or it
  /// is mapped in the stream's order and counted (kKeep, MappingResult::stamps_out_of_order; for
  /// logs whose stamps are the logger's, not the sensor's, such as CARMEN's).
  enum class BadStamps { kError, kDrop, kKeep };
  BadStamps bad_stamps = BadStamps::kError;
  double max_stamp_gap_s = 300.0;  ///< s; <= 0: no limit
  /// Lets another thread read what was mapped so far (may be null; must outlive the run).
  LiveMapping* live = nullptr;
  /// Called after every filter update whose reading carries keyframe images
  /// (ScanReading::keyframe_color), with the filter just updated by it: place recognition adds its
  /// loop observations there (tools/testbed/loop_closure.hpp). May be null.
  std::function<void(const ScanReading&, slam::RbpfSlam*)> on_keyframe;
  /// Called after every filter update with the reading it used (e.g. to write the processed scans
  /// for a peer filter to map the same input). May be null.
  std::function<void(const ScanReading&)> on_update;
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
  double wall_seconds = 0.0;  ///< the loop, reading included
  /// s of sensor time: the sum of the plausible steps between scan stamps (first to last scan
  /// when every stamp is plausible).
  double sensor_seconds = 0.0;
  std::int64_t images_skipped = 0;          ///< frames read without image (ScanReading)
  std::vector<double> update_ms;            ///< wall ms of every filter update
  std::vector<slam::UpdateReport> updates;  ///< the filter's report of every update but the first
  bool stopped = false;     ///< ended by should_stop or the duration, not the stream's end
  long stamps_dropped = 0;  ///< scans dropped for an implausible stamp (MappingOptions::bad_stamps)
  long stamps_out_of_order = 0;  ///< scans kept despite an implausible stamp (BadStamps::kKeep)
};

/// Maps from `source` until it ends, `duration_s` of sensor time passed, or `should_stop` (may be
/// null; asked before every scan, e.g. whether Ctrl-C was pressed) returns true. Returns false with
/// `*error` on a source error, an implausible stamp (MappingOptions::bad_stamps) or when the filter
/// throws on a scan; the result then holds what was mapped up to the scan before.
bool RunMapping(ScanSource* source, const slam::RbpfOptions& slam_options,
                const MappingOptions& options, const std::function<bool()>& should_stop,
                MappingResult* result, std::string* error);

/// What a running RunMapping has mapped, readable from another thread: the watchdog of
/// tools/testbed/mapping_run.hpp writes it when a device or the filter hangs. RunMapping holds
/// the filter (filter_mutex_) except while it waits for the source's next scan, so a run hung in
/// a device read is read exactly; a run hung in a filter update can only give the snapshot taken
/// after an earlier update (one at the first update, then at most every snapshot_interval_s of
/// wall time: copying the path and building the map costs a few milliseconds).
class LiveMapping {
 public:
  explicit LiveMapping(double snapshot_interval_s = 10.0)
      : snapshot_interval_s_(snapshot_interval_s) {}
  /// What was mapped up to the last scan: the filter's state when it is free within `wait`
  /// (`*from_snapshot` false), else the last snapshot (true). False when nothing was mapped yet.
  bool Read(std::chrono::milliseconds wait, MappingResult* result, bool* from_snapshot);

  // For RunMapping: the filter and its result while a run goes on (held from Attach to Detach
  // except between BeginWait and EndWait), and a snapshot after an update (AfterUpdate).
  void Attach(const slam::RbpfSlam* slam, const MappingResult* result);
  void BeginWait() { filter_mutex_.unlock(); }
  void EndWait() { filter_mutex_.lock(); }
  void AfterUpdate();
  void Detach();

 private:
  double snapshot_interval_s_;
  std::mutex filter_mutex_;
  const slam::RbpfSlam* slam_ = nullptr;   // guarded by filter_mutex_
  const MappingResult* result_ = nullptr;  // guarded by filter_mutex_
  std::mutex snapshot_mutex_;
  std::optional<MappingResult> snapshot_;  // guarded by snapshot_mutex_
  std::chrono::steady_clock::time_point snapshot_time_;
};

/// `result` with the filter's outputs (best path and map, counters) filled in, and its ground
/// truth dropped unless every processed scan has one (else it cannot be compared by index).
void CompleteMappingResult(const slam::RbpfSlam& slam, MappingResult* result);

}  // namespace testbed::hal
