// RecordingWriter (hal/recording.hpp): a recording written to a temporary file in the target's
// folder, record by record, and renamed into place by Finish.
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>

#include "hal/recording.hpp"
#include "hal/recording_codec.hpp"

namespace testbed::hal {
namespace {

using codec::EncodeDepthRows;
using codec::kDepthDelta;
using codec::PutF64;
using codec::PutU;

std::string EncodeHeader(const RecordingHeader& h) {
  std::string body;
  const WheelGeometry& w = h.geometry.wheels;
  const CameraMount& c = h.geometry.camera;
  for (double d : {w.wheel_radius, w.track_width, w.ticks_per_revolution, c.x, c.y, c.z, c.roll,
                   c.pitch, c.yaw})
    PutF64(&body, d);
  PutU(&body, static_cast<std::uint32_t>(h.intrinsics.width), 4);
  PutU(&body, static_cast<std::uint32_t>(h.intrinsics.height), 4);
  for (double d : {h.intrinsics.fx, h.intrinsics.fy, h.intrinsics.cx, h.intrinsics.cy})
    PutF64(&body, d);
  PutU(&body, h.has_ground_truth ? 1 : 0, 1);
  PutU(&body, h.robot_name.size(), 4);
  body += h.robot_name;
  std::string out(kRecordingMagic, sizeof kRecordingMagic);
  PutU(&out, kRecordingVersion, 4);
  PutU(&out, body.size(), 4);
  return out + body;
}

}  // namespace

// ---- writer ----

std::unique_ptr<RecordingWriter> RecordingWriter::Create(const std::string& path,
                                                         const RecordingHeader& header,
                                                         std::string* error) {
  std::unique_ptr<RecordingWriter> w(new RecordingWriter());
  w->path_ = path;
  w->header_ = header;
  std::string temp = path + ".partial-XXXXXX";
  const int fd = mkstemp(temp.data());
  if (fd < 0) {
    *error = path + ": cannot create a file in its folder: " + std::strerror(errno);
    return nullptr;
  }
  w->temp_path_ = temp;
  w->file_ = fdopen(fd, "wb");
  if (!w->file_) {
    ::close(fd);
    *error = path + ": cannot open: " + std::strerror(errno);
    return nullptr;
  }
  std::setvbuf(w->file_, nullptr, _IOFBF, 1 << 20);
  const std::string bytes = EncodeHeader(header);
  if (std::fwrite(bytes.data(), 1, bytes.size(), w->file_) != bytes.size()) {
    *error = path + ": write failed: " + std::strerror(errno);
    return nullptr;
  }
  w->bytes_ = bytes.size();
  return w;
}

RecordingWriter::~RecordingWriter() {
  if (file_) std::fclose(file_);
  if (!temp_path_.empty()) std::remove(temp_path_.c_str());
}

bool RecordingWriter::Fail(const std::string& what) {
  if (error_.empty()) error_ = path_ + ": " + what;
  return false;
}

bool RecordingWriter::Write(RecordType type, std::int64_t stamp_ns, const std::string& payload) {
  if (!error_.empty()) return false;
  if (!file_) return Fail("the recording is already finished");
  std::string head;
  PutU(&head, static_cast<std::uint8_t>(type), 1);
  PutU(&head, type == RecordType::kDepth ? kDepthDelta : 0, 1);
  PutU(&head, 0, 2);
  PutU(&head, payload.size(), 4);
  PutU(&head, static_cast<std::uint64_t>(stamp_ns), 8);
  if (std::fwrite(head.data(), 1, head.size(), file_) != head.size() ||
      std::fwrite(payload.data(), 1, payload.size(), file_) != payload.size()) {
    return Fail(std::string("write failed: ") + std::strerror(errno));
  }
  ++records_;
  bytes_ += head.size() + payload.size();
  return true;
}

bool RecordingWriter::WriteDepth(const DepthFrame& f) {
  const CameraIntrinsics& k = header_.intrinsics;
  if (f.intrinsics.width != k.width || f.intrinsics.height != k.height ||
      f.depth_m.size() != static_cast<std::size_t>(k.width) * k.height) {
    return Fail("depth frame of " + std::to_string(f.intrinsics.width) + "x" +
                std::to_string(f.intrinsics.height) + " does not match the recording's " +
                std::to_string(k.width) + "x" + std::to_string(k.height));
  }
  std::vector<std::uint16_t> mm(f.depth_m.size());
  for (std::size_t i = 0; i < mm.size(); ++i) mm[i] = DepthToMillimetres(f.depth_m[i]);
  buffer_.clear();
  PutU(&buffer_, static_cast<std::uint32_t>(k.width), 4);
  PutU(&buffer_, static_cast<std::uint32_t>(k.height), 4);
  EncodeDepthRows(mm, k.width, &buffer_);
  return Write(RecordType::kDepth, f.stamp_ns, buffer_);
}

bool RecordingWriter::WriteColor(const ColorFrame& f) {
  if (f.width != header_.intrinsics.width || f.height != header_.intrinsics.height ||
      f.rgb.size() != static_cast<std::size_t>(f.width) * f.height * 3) {
    return Fail("color frame of " + std::to_string(f.width) + "x" + std::to_string(f.height) +
                " does not match the recording's intrinsics");
  }
  buffer_.clear();
  PutU(&buffer_, static_cast<std::uint32_t>(f.width), 4);
  PutU(&buffer_, static_cast<std::uint32_t>(f.height), 4);
  if (!codec::DeflateColor(f.rgb, f.width, &filtered_, &buffer_))
    return Fail("cannot compress a color frame");
  return Write(RecordType::kColorDeflate, f.stamp_ns, buffer_);
}

bool RecordingWriter::WriteEncoders(const WheelEncoderSample& s) {
  buffer_.clear();
  PutU(&buffer_, s.left_ticks, 2);
  PutU(&buffer_, s.right_ticks, 2);
  return Write(RecordType::kEncoders, s.stamp_ns, buffer_);
}

bool RecordingWriter::WriteGyro(const GyroSample& s) {
  buffer_.clear();
  PutF64(&buffer_, s.yaw_rate);
  PutU(&buffer_, s.has_angle ? 1 : 0, 1);
  PutF64(&buffer_, s.yaw_angle);
  return Write(RecordType::kGyro, s.stamp_ns, buffer_);
}

bool RecordingWriter::WriteGroundTruth(const slam::StampedPose& p) {
  buffer_.clear();
  PutF64(&buffer_, p.pose.x);
  PutF64(&buffer_, p.pose.y);
  PutF64(&buffer_, p.pose.theta);
  return Write(RecordType::kGroundTruth, p.stamp_ns, buffer_);
}

bool RecordingWriter::Finish() {
  buffer_.clear();
  PutU(&buffer_, records_, 8);
  if (!Write(RecordType::kEnd, 0, buffer_)) return false;
  const bool flushed = std::fflush(file_) == 0 && fsync(fileno(file_)) == 0;
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  if (!flushed || !closed) return Fail(std::string("write failed: ") + std::strerror(errno));
  if (std::rename(temp_path_.c_str(), path_.c_str()) != 0)
    return Fail(std::string("cannot rename the temporary file into place: ") +
                std::strerror(errno));
  temp_path_.clear();
  return true;
}

}  // namespace testbed::hal
