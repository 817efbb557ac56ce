#include "hal/recording.hpp"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>

#include "hal/recording_codec.hpp"

namespace testbed::hal {
namespace {

using codec::ByteReader;
using codec::DecodeDepthRows;
using codec::EncodeDepthRows;
using codec::PutF64;
using codec::PutU;

constexpr std::size_t kRecordHeaderBytes = 16;  // type, encoding, reserved, length, stamp
constexpr std::uint32_t kMaxPayload = 64u * 1024u * 1024u;  // larger than any frame: corruption

// Reads `length` bytes into `*out` a MiB at a time, so that a corrupt length (up to kMaxPayload)
// costs no more memory than the bytes the file really holds. False when the file ends first.
bool ReadPayload(std::FILE* file, std::uint64_t length, std::string* out) {
  constexpr std::size_t kChunk = 1u << 20;
  out->clear();
  while (out->size() < length) {
    const std::size_t at = out->size();
    const std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(kChunk, length - at));
    out->resize(at + n);
    const std::size_t got = std::fread(out->data() + at, 1, n, file);
    if (got != n) {
      out->resize(at + got);
      return false;
    }
  }
  return true;
}
constexpr std::uint8_t kDepthRaw = 0, kDepthDelta = 1;

// A depth record's payload: the header's width and height, then the pixels raw (16-bit mm) or
// delta coded (recording_codec.hpp). False when the payload does not hold exactly that.
bool DecodeDepthRecord(ByteReader* p, std::uint64_t encoding, const CameraIntrinsics& k,
                       DepthFrame* depth) {
  int w = 0, hgt = 0;
  if (!(p->I32(&w) && p->I32(&hgt) && w == k.width && hgt == k.height)) return false;
  if (encoding == kDepthDelta) return DecodeDepthRows(p, w, hgt, &depth->depth_m) && p->left() == 0;
  if (encoding != kDepthRaw) return false;
  const bool ok = p->left() == static_cast<std::size_t>(w) * hgt * 2;
  depth->depth_m.resize(ok ? static_cast<std::size_t>(w) * hgt : 0);
  for (std::size_t i = 0; ok && i < depth->depth_m.size(); ++i) {
    std::uint64_t mm = 0;
    p->U(2, &mm);
    depth->depth_m[i] = static_cast<float>(mm) / 1000.0f;
  }
  return ok;
}

// A color record's payload: width, height, then 3 bytes a pixel.
bool DecodeColorRecord(ByteReader* p, ColorFrame* color) {
  int w = 0, hgt = 0;
  if (!(p->I32(&w) && p->I32(&hgt) && w > 0 && hgt > 0 &&
        p->left() == static_cast<std::size_t>(w) * hgt * 3))
    return false;
  color->width = w;
  color->height = hgt;
  color->rgb.assign(p->here(), p->here() + p->left());
  return true;
}

// A compressed color record's payload: width and height (the recording's), then the deflated
// filtered pixels (codec::InflateColor).
bool DecodeColorDeflateRecord(ByteReader* p, const CameraIntrinsics& k, ColorFrame* color) {
  int w = 0, hgt = 0;
  if (!(p->I32(&w) && p->I32(&hgt) && w == k.width && hgt == k.height && w > 0 && hgt > 0))
    return false;
  if (!codec::InflateColor(p->here(), p->left(), w, hgt, &color->rgb)) return false;
  color->width = w;
  color->height = hgt;
  return true;
}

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

bool DecodeHeaderBody(const std::string& body, RecordingHeader* h) {
  ByteReader r(body);
  WheelGeometry& w = h->geometry.wheels;
  CameraMount& c = h->geometry.camera;
  for (double* d : {&w.wheel_radius, &w.track_width, &w.ticks_per_revolution, &c.x, &c.y, &c.z,
                    &c.roll, &c.pitch, &c.yaw})
    if (!r.F64(d)) return false;
  if (!r.I32(&h->intrinsics.width) || !r.I32(&h->intrinsics.height)) return false;
  for (double* d : {&h->intrinsics.fx, &h->intrinsics.fy, &h->intrinsics.cx, &h->intrinsics.cy})
    if (!r.F64(d)) return false;
  std::uint64_t gt = 0, n = 0;
  if (!r.U(1, &gt) || !r.U(4, &n) || n > r.left()) return false;
  h->has_ground_truth = gt != 0;
  h->robot_name.assign(reinterpret_cast<const char*>(r.here()), n);
  return true;
}

}  // namespace

std::uint16_t DepthToMillimetres(float depth_m) {
  // NaN, infinities, negative and beyond 65.535 m are "no measurement", as 0 in the camera's
  // format.
  if (!(depth_m > 0.0f) || !(depth_m < 65.5355f)) return 0;
  return static_cast<std::uint16_t>(std::lround(depth_m * 1000.0));
}

bool IsRecording(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return false;
  char magic[sizeof kRecordingMagic];
  const bool ok = std::fread(magic, 1, sizeof magic, f) == sizeof magic &&
                  std::memcmp(magic, kRecordingMagic, sizeof magic) == 0;
  std::fclose(f);
  return ok;
}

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

// ---- reader ----

std::unique_ptr<RecordingReader> RecordingReader::Open(const std::string& path,
                                                       std::string* error) {
  std::unique_ptr<RecordingReader> r(new RecordingReader());
  r->path_ = path;
  r->file_ = std::fopen(path.c_str(), "rb");
  if (!r->file_) {
    *error = path + ": cannot open: " + std::strerror(errno);
    return nullptr;
  }
  std::setvbuf(r->file_, nullptr, _IOFBF, 1 << 20);
  std::string fixed(16, '\0');
  if (std::fread(fixed.data(), 1, fixed.size(), r->file_) != fixed.size() ||
      std::memcmp(fixed.data(), kRecordingMagic, sizeof kRecordingMagic) != 0) {
    *error = path + ": not a testbed recording (no TBRECORD magic)";
    return nullptr;
  }
  ByteReader head(fixed);
  head.Skip(sizeof kRecordingMagic);
  std::uint64_t version = 0, length = 0;
  head.U(4, &version);
  head.U(4, &length);
  if (version != kRecordingVersion) {
    *error = path + ": recording format version " + std::to_string(version) +
             ", this testbed reads " + std::to_string(kRecordingVersion);
    return nullptr;
  }
  std::string body;
  if (length >= kMaxPayload || !ReadPayload(r->file_, length, &body) ||
      !DecodeHeaderBody(body, &r->header_)) {
    *error = path + ": truncated or corrupt recording header";
    return nullptr;
  }
  const CameraIntrinsics& k = r->header_.intrinsics;
  if (k.width <= 0 || k.height <= 0 || k.width > 8192 || k.height > 8192 || !(k.fx > 0) ||
      !(k.fy > 0)) {
    *error = path + ": recording header holds impossible intrinsics";
    return nullptr;
  }
  r->offset_ = fixed.size() + body.size();
  return r;
}

RecordingReader::~RecordingReader() {
  if (file_) std::fclose(file_);
}

ReadStatus RecordingReader::Fail(const std::string& what) {
  error_ = path_ + ": record " + std::to_string(records_) + " at byte " + std::to_string(offset_) +
           ": " + what;
  return ReadStatus::kError;
}

ReadStatus RecordingReader::Next(Record* record) {
  if (ended_) return ReadStatus::kEndOfStream;
  if (!error_.empty()) return ReadStatus::kError;
  std::string head(kRecordHeaderBytes, '\0');
  const std::size_t got = std::fread(head.data(), 1, head.size(), file_);
  if (got != head.size()) {
    return Fail(got == 0 ? "the file ends without an end record (truncated: was the recording "
                           "interrupted?)"
                         : "truncated record header");
  }
  ByteReader h(head);
  std::uint64_t type = 0, encoding = 0, reserved = 0, length = 0, stamp = 0;
  h.U(1, &type);
  h.U(1, &encoding);
  h.U(2, &reserved);
  h.U(4, &length);
  h.U(8, &stamp);
  if (length > kMaxPayload) return Fail("impossible record length " + std::to_string(length));
  if (!ReadPayload(file_, length, &buffer_)) return Fail("truncated record");
  ByteReader p(buffer_);
  record->type = static_cast<RecordType>(type);
  record->stamp_ns = static_cast<std::int64_t>(stamp);
  switch (record->type) {
    case RecordType::kDepth:
      record->depth.stamp_ns = record->stamp_ns;
      record->depth.intrinsics = header_.intrinsics;
      if (!DecodeDepthRecord(&p, encoding, header_.intrinsics, &record->depth))
        return Fail("corrupt depth frame");
      break;
    case RecordType::kColor:
      record->color.stamp_ns = record->stamp_ns;
      if (!DecodeColorRecord(&p, &record->color)) return Fail("corrupt color frame");
      break;
    case RecordType::kColorDeflate:
      record->type = RecordType::kColor;  // to the reader, one kind of color frame
      record->color.stamp_ns = record->stamp_ns;
      if (!DecodeColorDeflateRecord(&p, header_.intrinsics, &record->color))
        return Fail("corrupt color frame");
      break;
    case RecordType::kEncoders: {
      std::uint64_t l = 0, r = 0;
      if (!(p.U(2, &l) && p.U(2, &r) && p.left() == 0)) return Fail("corrupt encoder sample");
      record->encoders = {record->stamp_ns, static_cast<std::uint16_t>(l),
                          static_cast<std::uint16_t>(r)};
      break;
    }
    case RecordType::kGyro: {
      std::uint64_t has_angle = 0;
      GyroSample& g = record->gyro;
      if (!(p.F64(&g.yaw_rate) && p.U(1, &has_angle) && p.F64(&g.yaw_angle) && p.left() == 0))
        return Fail("corrupt gyro sample");
      g.stamp_ns = record->stamp_ns;
      g.has_angle = has_angle != 0;
      break;
    }
    case RecordType::kGroundTruth: {
      slam::Pose2& q = record->ground_truth.pose;
      if (!(p.F64(&q.x) && p.F64(&q.y) && p.F64(&q.theta) && p.left() == 0))
        return Fail("corrupt ground-truth pose");
      record->ground_truth.stamp_ns = record->stamp_ns;
      break;
    }
    case RecordType::kEnd: {
      std::uint64_t count = 0;
      if (!(p.U(8, &count) && p.left() == 0)) return Fail("corrupt end record");
      if (count != records_)
        return Fail("the end record counts " + std::to_string(count) + " records, the file holds " +
                    std::to_string(records_));
      ended_ = true;
      return ReadStatus::kEndOfStream;
    }
    default:
      return Fail("unknown record type " + std::to_string(type));
  }
  ++records_;
  offset_ += head.size() + length;
  return ReadStatus::kOk;
}

}  // namespace testbed::hal
