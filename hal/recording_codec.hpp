// The recording's byte-level coding (docs/RECORDING.md): little-endian integers and IEEE doubles,
// and the lossless delta coding of 16-bit depth rows. Internal to hal/recording.cpp and its tests.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace testbed::hal::codec {

// A depth record's encoding byte (docs/RECORDING.md): 16-bit millimetres raw, or delta coded.
constexpr std::uint8_t kDepthRaw = 0, kDepthDelta = 1;

// Little-endian serialisation (docs/RECORDING.md): integers LSB first, doubles as IEEE 754
// binary64.
inline void PutU(std::string* out, std::uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) out->push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}
inline void PutF64(std::string* out, double d) {
  std::uint64_t v;
  std::memcpy(&v, &d, 8);
  PutU(out, v, 8);
}

class ByteReader {
 public:
  explicit ByteReader(const std::string& data) : data_(data) {}
  bool U(int bytes, std::uint64_t* v) {
    if (pos_ + bytes > data_.size()) return false;
    *v = 0;
    for (int i = 0; i < bytes; ++i)
      *v |= static_cast<std::uint64_t>(static_cast<unsigned char>(data_[pos_ + i])) << (8 * i);
    pos_ += bytes;
    return true;
  }
  bool F64(double* d) {
    std::uint64_t v = 0;
    if (!U(8, &v)) return false;
    std::memcpy(d, &v, 8);
    return true;
  }
  bool I32(int* i) {
    std::uint64_t v = 0;
    if (!U(4, &v)) return false;
    *i = static_cast<std::int32_t>(static_cast<std::uint32_t>(v));
    return true;
  }
  std::size_t pos() const { return pos_; }
  std::size_t left() const { return data_.size() - pos_; }
  const unsigned char* here() const {
    return reinterpret_cast<const unsigned char*>(data_.data()) + pos_;
  }
  void Skip(std::size_t n) { pos_ += n; }

 private:
  const std::string& data_;
  std::size_t pos_ = 0;
};

/// Appends the delta-coded rows of `mm` (width x rows, row-major, millimetres, 0 = no measurement).
void EncodeDepthRows(const std::vector<std::uint16_t>& mm, int width, std::string* out);

/// Decodes width x height pixels from `r` into metres (mm / 1000). False on corrupt data.
bool DecodeDepthRows(ByteReader* r, int width, int height, std::vector<float>* depth);

// Color frames (docs/RECORDING.md, record type 6): PNG's Sub filter (each byte minus the one 3
// before it in its row, mod 256), then zlib's deflate at level 1. A rendered or camera image's
// neighbouring pixels differ little, so the filtered bytes cluster at 0 and compress several
// times. DeflateColor appends to `out` (`scratch` is reused between frames); false when zlib fails.
bool DeflateColor(const std::vector<std::uint8_t>& rgb, int width,
                  std::vector<std::uint8_t>* scratch, std::string* out);
// The inverse, into width x height x 3 bytes; false unless the data inflate to exactly that.
bool InflateColor(const unsigned char* data, std::size_t size, int width, int height,
                  std::vector<std::uint8_t>* rgb);

}  // namespace testbed::hal::codec
