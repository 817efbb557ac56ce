// The replay backend: HAL devices that read a testbed recording (hal/recording.hpp) back frame for
// frame, and a scan source over a CARMEN log (slam-tools' hal/carmen_log.hpp) for laser logs, which
// have no depth camera to convert.
//
// Recording replay: the camera, base and gyro share one reader. Reads follow the live reading model
// of hal/devices.hpp: DepthCamera::Read returns the next depth frame (with the color frame recorded
// at its stamp, if any); Base/Gyro reads return every sample read so far stamped at or before
// `until_ns`, reading ahead in the file as far as needed. Replays run as fast as the consumer
// reads.
#pragma once

#include <cstdint>
#include <deque>
#include <memory>
#include <string>
#include <vector>

#include "hal/carmen_log.hpp"
#include "hal/devices.hpp"
#include "hal/mapping_loop.hpp"
#include "hal/pose_interpolation.hpp"
#include "hal/recording.hpp"

namespace testbed::hal {

class RecordingReplay {
 public:
  /// Null with `*error` when the file cannot be opened or is not a recording.
  static std::unique_ptr<RecordingReplay> Open(const std::string& path, std::string* error);
  ~RecordingReplay();

  DepthCamera& camera();
  Base& base();
  Gyro& gyro();
  Clock& clock();  ///< the stamp of the last record read
  const RecordingHeader& header() const;

  /// The recorded true pose at `stamp_ns` (exact stamp, else linear between the recorded poses
  /// around it, at most 100 ms apart). False when the recording has none there.
  bool GroundTruthAt(std::int64_t stamp_ns, slam::Pose2* pose) const;

  struct Stats {
    std::uint64_t depth_frames = 0, color_frames = 0, encoder_samples = 0, gyro_samples = 0,
                  ground_truth_poses = 0;
  };
  Stats stats() const;

  struct State;  // internal: the reader and the queues the devices share

 private:
  explicit RecordingReplay(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
  std::unique_ptr<struct RecordingReplayDevices> devices_;
};

/// Scans and odometry of a CARMEN log, in file order (laser messages; the odometry is each
/// message's odometry triple). No ground truth: a corrected log's poses are only the ground truth
/// of its own uncorrupted odometry; give one with `ground_truth` (a trajectory file,
/// hal/trajectory_io.hpp).
class CarmenScanSource : public ScanSource {
 public:
  /// Reads the whole log; false with `*error` when it cannot be read or holds no laser scan.
  /// Malformed lines are warnings (warnings()), as for `testbed replay`.
  static std::unique_ptr<CarmenScanSource> Open(const std::string& path,
                                                const CarmenReadOptions& options,
                                                std::string* error);
  ReadStatus Next(slam::LaserScan* scan, slam::OdometryReading* odometry) override;
  std::string LastError() const override { return ""; }
  bool GroundTruthAt(std::int64_t stamp_ns, slam::Pose2* pose) const override;

  /// Ground truth for the log (e.g. the groundtruth.txt `testbed corrupt` writes), matched by stamp
  /// (logs are not always in stamp order: the poses are sorted here).
  void SetGroundTruth(std::vector<slam::StampedPose> poses);
  const std::vector<std::string>& warnings() const { return log_.warnings; }
  std::size_t size() const { return log_.scans.size(); }

 private:
  CarmenLog log_;
  std::size_t next_ = 0;
  std::vector<slam::StampedPose> ground_truth_;
};

}  // namespace testbed::hal
