#include "hal/recording_codec.hpp"

#include <zlib.h>

#include "hal/deflate.hpp"

namespace testbed::hal::codec {

// Depth rows, delta coded (docs/RECORDING.md): per row the prediction starts at 0 and is the last
// non-zero value; a byte b < 0x80 is the delta b - 63 (-63..64), 0x80 | (n - 1) a run of n zeros
// (1..64), 0xC0 followed by the value (u16) any other value.
void EncodeDepthRows(const std::vector<std::uint16_t>& mm, int width, std::string* out) {
  const int height = static_cast<int>(mm.size()) / width;
  for (int v = 0; v < height; ++v) {
    const std::uint16_t* row = mm.data() + static_cast<std::size_t>(v) * width;
    int prediction = 0;
    for (int u = 0; u < width;) {
      if (row[u] == 0) {
        int n = 1;
        while (u + n < width && n < 64 && row[u + n] == 0) ++n;
        out->push_back(static_cast<char>(0x80 | (n - 1)));
        u += n;
        continue;
      }
      const int delta = row[u] - prediction;
      if (delta >= -63 && delta <= 64) {
        out->push_back(static_cast<char>(delta + 63));
      } else {
        out->push_back(static_cast<char>(0xC0));
        PutU(out, row[u], 2);
      }
      prediction = row[u];
      ++u;
    }
  }
}

bool DecodeDepthRows(ByteReader* r, int width, int height, std::vector<float>* depth) {
  // A byte codes at most 64 pixels of one row: refuse data too short for the frame before
  // allocating it (a 167-byte file claiming 8192 x 8192 pixels allocated 256 MB).
  if (r->left() < static_cast<std::size_t>(height) * ((static_cast<std::size_t>(width) + 63) / 64))
    return false;
  depth->resize(static_cast<std::size_t>(width) * height);
  float* out = depth->data();
  for (int v = 0; v < height; ++v) {
    int prediction = 0;
    for (int u = 0; u < width;) {
      if (r->left() == 0) return false;
      const unsigned char b = *r->here();
      r->Skip(1);
      if (b < 0x80) {
        prediction += b - 63;
        if (prediction <= 0 || prediction > 65535) return false;
        out[u++] = static_cast<float>(prediction) / 1000.0f;
      } else if (b < 0xC0) {
        const int n = (b & 0x3f) + 1;
        if (u + n > width) return false;
        for (int i = 0; i < n; ++i) out[u++] = 0.0f;
      } else if (b == 0xC0) {
        std::uint64_t value;
        if (!r->U(2, &value) || value == 0) return false;
        prediction = static_cast<int>(value);
        out[u++] = static_cast<float>(prediction) / 1000.0f;
      } else {
        return false;
      }
    }
    out += width;
  }
  return true;
}

bool DeflateColor(const std::vector<std::uint8_t>& rgb, int width,
                  std::vector<std::uint8_t>* scratch, std::string* out) {
  const std::size_t row = static_cast<std::size_t>(width) * 3;
  scratch->resize(rgb.size());
  for (std::size_t r = 0; r < rgb.size(); r += row) {
    for (std::size_t i = 0; i < row; ++i)
      (*scratch)[r + i] = static_cast<std::uint8_t>(rgb[r + i] - (i >= 3 ? rgb[r + i - 3] : 0));
  }
  return AppendDeflated(scratch->data(), scratch->size(), out);
}

bool InflateColor(const unsigned char* data, std::size_t size, int width, int height,
                  std::vector<std::uint8_t>* rgb) {
  const std::size_t row = static_cast<std::size_t>(width) * 3;
  rgb->resize(row * static_cast<std::size_t>(height));
  uLongf got = static_cast<uLongf>(rgb->size());
  if (uncompress(rgb->data(), &got, data, static_cast<uLong>(size)) != Z_OK || got != rgb->size())
    return false;
  for (std::size_t r = 0; r < rgb->size(); r += row) {
    for (std::size_t i = 3; i < row; ++i)
      (*rgb)[r + i] = static_cast<std::uint8_t>((*rgb)[r + i] + (*rgb)[r + i - 3]);
  }
  return true;
}

}  // namespace testbed::hal::codec
