#include "hal/png_image.hpp"

#include <zlib.h>

#include "hal/deflate.hpp"

namespace testbed::hal {

namespace {

void PutBigEndian32(std::uint32_t v, std::string* out) {
  const char bytes[4] = {static_cast<char>(v >> 24), static_cast<char>(v >> 16),
                         static_cast<char>(v >> 8), static_cast<char>(v)};
  out->append(bytes, 4);
}

// A chunk: its data's length, its type, the data, and the CRC-32 of type and data.
void PutChunk(const char type[4], const std::string& data, std::string* out) {
  PutBigEndian32(static_cast<std::uint32_t>(data.size()), out);
  const std::size_t start = out->size();
  out->append(type, 4);
  out->append(data);
  const auto* crc_bytes = reinterpret_cast<const Bytef*>(out->data() + start);
  PutBigEndian32(static_cast<std::uint32_t>(
                     crc32(crc32(0L, Z_NULL, 0), crc_bytes, static_cast<uInt>(4 + data.size()))),
                 out);
}

bool CheckSize(int width, int height, std::size_t samples, std::size_t per_pixel,
               std::string* error) {
  if (width <= 0 || height <= 0 ||
      samples != static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * per_pixel) {
    *error = "PNG: " + std::to_string(samples) + " samples for a " + std::to_string(width) + "x" +
             std::to_string(height) + " image of " + std::to_string(per_pixel) + " a pixel";
    return false;
  }
  return true;
}

// The file: signature, IHDR, one IDAT with the zlib stream of the rows (each led by its filter
// type, 0), IEND. `rows` holds the filtered rows already.
bool Assemble(int width, int height, int bit_depth, int color_type, const std::string& rows,
              std::string* png, std::string* error) {
  std::string deflated;
  if (!AppendDeflated(rows.data(), rows.size(), &deflated)) {
    *error = "PNG: zlib could not compress the image";
    return false;
  }
  std::string header;
  PutBigEndian32(static_cast<std::uint32_t>(width), &header);
  PutBigEndian32(static_cast<std::uint32_t>(height), &header);
  header.push_back(static_cast<char>(bit_depth));
  header.push_back(static_cast<char>(color_type));
  header.append(3, '\0');  // compression 0 (deflate), filter method 0, no interlace
  png->assign("\x89PNG\r\n\x1a\n", 8);
  PutChunk("IHDR", header, png);
  PutChunk("IDAT", deflated, png);
  PutChunk("IEND", std::string(), png);
  return true;
}

}  // namespace

bool EncodePng8(int width, int height, int channels, const std::vector<std::uint8_t>& samples,
                std::string* png, std::string* error) {
  if (channels != 1 && channels != 3) {
    *error = "PNG: " + std::to_string(channels) + " channels (1 or 3 expected)";
    return false;
  }
  if (!CheckSize(width, height, samples.size(), static_cast<std::size_t>(channels), error)) {
    return false;
  }
  const std::size_t stride = static_cast<std::size_t>(width) * channels;
  std::string rows;
  rows.reserve((stride + 1) * height);
  for (int v = 0; v < height; ++v) {
    rows.push_back('\0');
    rows.append(reinterpret_cast<const char*>(samples.data() + v * stride), stride);
  }
  return Assemble(width, height, 8, channels == 1 ? 0 : 2, rows, png, error);
}

bool EncodePng16(int width, int height, const std::vector<std::uint16_t>& samples, std::string* png,
                 std::string* error) {
  if (!CheckSize(width, height, samples.size(), 1, error)) return false;
  std::string rows;
  rows.reserve((2 * static_cast<std::size_t>(width) + 1) * height);
  for (int v = 0; v < height; ++v) {
    rows.push_back('\0');
    for (int u = 0; u < width; ++u) {
      const std::uint16_t s = samples[static_cast<std::size_t>(v) * width + u];
      rows.push_back(static_cast<char>(s >> 8));  // PNG stores samples most significant first
      rows.push_back(static_cast<char>(s & 0xff));
    }
  }
  return Assemble(width, height, 16, 0, rows, png, error);
}

}  // namespace testbed::hal
