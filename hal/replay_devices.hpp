// The replay backend: HAL devices that read a testbed recording (hal/recording.hpp) back frame for
// frame, and a scan source over a CARMEN log (hal/carmen_stream.hpp) for laser logs, which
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
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "hal/carmen_stream.hpp"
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

/// Scans and odometry of a CARMEN log, in file order, read one message at a time
/// (hal/carmen_stream.hpp: the log may be a pipe or a FIFO, and its length costs no memory). No
/// ground truth: a corrected log's poses are only the ground truth of its own uncorrupted
/// odometry; give one with `ground_truth` (a trajectory file, hal/trajectory_io.hpp).
class CarmenScanSource : public ScanSource {
 public:
  /// Null with `*error` when the file cannot be opened. A log that ends without a laser scan is an
  /// error of Next; malformed lines are skipped and counted (stream()).
  static std::unique_ptr<CarmenScanSource> Open(const std::string& path,
                                                const CarmenReadOptions& options,
                                                std::string* error);
  ReadStatus Next(ScanReading* reading) override;
  std::string LastError() const override { return error_; }

  /// Ground truth for the log (e.g. the groundtruth.txt `testbed corrupt` writes), matched by stamp
  /// (logs are not always in stamp order: the poses are sorted here).
  void SetGroundTruth(std::vector<slam::StampedPose> poses);
  /// The given ground truth at `stamp_ns` (exact stamps only); false when there is none.
  bool GroundTruthAt(std::int64_t stamp_ns, slam::Pose2* pose) const;
  const CarmenStream& stream() const { return *stream_; }
  std::size_t scans_read() const { return scans_read_; }

 private:
  std::string path_;
  std::unique_ptr<std::ifstream> file_;
  std::unique_ptr<CarmenStream> stream_;
  std::size_t scans_read_ = 0;
  std::string error_;
  std::vector<slam::StampedPose> ground_truth_;
};

}  // namespace testbed::hal
