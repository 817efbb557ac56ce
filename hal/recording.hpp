// The testbed recording: a binary file of every sensor stream a robot produced (depth, color,
// encoders, gyro, ground truth), written by `testbed record` from any backend and read back by the
// replay backend frame for frame. Format: docs/RECORDING.md.
#pragma once

#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "hal/devices.hpp"
#include "hal/robot_config.hpp"
#include "hal/sensor_data.hpp"
#include "slam/sensor_data.hpp"

namespace testbed::hal {

/// The file's first 8 bytes.
constexpr char kRecordingMagic[8] = {'T', 'B', 'R', 'E', 'C', 'O', 'R', 'D'};
constexpr std::uint32_t kRecordingVersion = 1;

struct RecordingHeader {
  std::string robot_name;
  RobotGeometry geometry;         ///< as the recording robot's odometry believed it
  CameraIntrinsics intrinsics;    ///< of every depth (and color) frame
  bool has_ground_truth = false;  ///< the backend knew the true pose (simulation)
};

enum class RecordType : std::uint8_t {
  kDepth = 1,
  kColor = 2,
  kEncoders = 3,
  kGyro = 4,
  kGroundTruth = 5,
  kColorDeflate = 6,  ///< a color frame, Sub-filtered and deflated (what the writer writes)
  kEnd = 255,
};

/// One record read back. Only the member of `type` is filled.
struct Record {
  RecordType type = RecordType::kEnd;
  std::int64_t stamp_ns = 0;
  DepthFrame depth;
  ColorFrame color;
  WheelEncoderSample encoders;
  GyroSample gyro;
  slam::StampedPose ground_truth;
};

/// Depth is stored as the Xtion delivers it: unsigned 16-bit millimetres, 0 = no measurement (so a
/// depth in metres is rounded to the millimetre; values from a recording read back exactly).
std::uint16_t DepthToMillimetres(float depth_m);

/// Writes to `path` through a temporary file in the same folder, renamed into place by Finish():
/// an interrupted recording never leaves a half-written file under the final name.
class RecordingWriter {
 public:
  /// Null with `*error` when the folder is not writable.
  static std::unique_ptr<RecordingWriter> Create(const std::string& path,
                                                 const RecordingHeader& header, std::string* error);
  ~RecordingWriter();  ///< without Finish(): removes the temporary file
  RecordingWriter(const RecordingWriter&) = delete;
  RecordingWriter& operator=(const RecordingWriter&) = delete;

  /// Each returns false (and the writer is failed: see error()) on a write error or a frame whose
  /// size differs from the header's intrinsics.
  bool WriteDepth(const DepthFrame& frame);
  bool WriteColor(const ColorFrame& frame);
  bool WriteEncoders(const WheelEncoderSample& sample);
  bool WriteGyro(const GyroSample& sample);
  bool WriteGroundTruth(const slam::StampedPose& pose);
  /// Writes the end record, flushes, closes and renames into place.
  bool Finish();

  const std::string& error() const { return error_; }
  std::uint64_t records() const { return records_; }
  std::uint64_t bytes() const { return bytes_; }

 private:
  RecordingWriter() = default;
  bool Write(RecordType type, std::int64_t stamp_ns, const std::string& payload);
  bool Fail(const std::string& what);

  std::string path_, temp_path_;
  std::FILE* file_ = nullptr;
  RecordingHeader header_;
  std::uint64_t records_ = 0, bytes_ = 0;
  std::string error_;
  std::string buffer_;                  // reused payload buffer
  std::vector<std::uint8_t> filtered_;  // a color frame after the Sub filter
};

class RecordingReader {
 public:
  /// Null with `*error` ("PATH: ...") when the file is missing, not a recording, or of another
  /// version.
  static std::unique_ptr<RecordingReader> Open(const std::string& path, std::string* error);
  ~RecordingReader();
  RecordingReader(const RecordingReader&) = delete;
  RecordingReader& operator=(const RecordingReader&) = delete;

  const RecordingHeader& header() const { return header_; }
  /// The next record: kOk; kEndOfStream after the end record; kError for a truncated or corrupt
  /// file (error() says where: "PATH: record N at byte B: ...").
  ReadStatus Next(Record* record);
  const std::string& error() const { return error_; }

 private:
  RecordingReader() = default;
  ReadStatus Fail(const std::string& what);

  std::string path_;
  std::FILE* file_ = nullptr;
  RecordingHeader header_;
  std::uint64_t records_ = 0, offset_ = 0;
  bool ended_ = false;
  std::string error_;
  std::string buffer_;
};

/// True when the file at `path` starts with kRecordingMagic.
bool IsRecording(const std::string& path);

}  // namespace testbed::hal
