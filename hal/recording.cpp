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
using codec::kDepthDelta;
using codec::kDepthRaw;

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
