#include "hal/png_image.hpp"

#include <gtest/gtest.h>
#include <zlib.h>

#include <cstdint>
#include <string>
#include <vector>

namespace testbed::hal {
namespace {

std::uint32_t BigEndian32(const std::string& s, std::size_t at) {
  auto b = [&](std::size_t i) {
    return static_cast<std::uint32_t>(static_cast<unsigned char>(s[i]));
  };
  return b(at) << 24 | b(at + 1) << 16 | b(at + 2) << 8 | b(at + 3);
}

// The decoder side, as the PNG specification reads a file: the signature, then chunks whose CRC
// must match; IHDR's fields; the IDAT stream inflated. Fails the test on any mismatch.
struct Decoded {
  std::uint32_t width = 0, height = 0;
  int bit_depth = 0, color_type = 0;
  std::string rows;  // inflated: each row led by its filter type
  std::vector<std::string> chunk_types;
};

Decoded Decode(const std::string& png) {
  Decoded d;
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  std::string idat;
  for (std::size_t at = 8; at + 12 <= png.size();) {
    const std::uint32_t length = BigEndian32(png, at);
    const std::string type = png.substr(at + 4, 4);
    const std::string data = png.substr(at + 8, length);
    const auto* bytes = reinterpret_cast<const Bytef*>(png.data() + at + 4);
    EXPECT_EQ(BigEndian32(png, at + 8 + length), crc32(crc32(0L, Z_NULL, 0), bytes, 4 + length))
        << type;
    d.chunk_types.push_back(type);
    if (type == "IHDR") {
      d.width = BigEndian32(data, 0);
      d.height = BigEndian32(data, 4);
      d.bit_depth = static_cast<unsigned char>(data[8]);
      d.color_type = static_cast<unsigned char>(data[9]);
      EXPECT_EQ(data.substr(10), std::string(3, '\0'));
    }
    if (type == "IDAT") idat += data;
    at += 12 + length;
  }
  uLongf size = 1 << 20;
  d.rows.assign(size, '\0');
  EXPECT_EQ(uncompress(reinterpret_cast<Bytef*>(d.rows.data()), &size,
                       reinterpret_cast<const Bytef*>(idat.data()), idat.size()),
            Z_OK);
  d.rows.resize(size);
  return d;
}

TEST(PngImage, GrayIsUnfilteredRowsFromTheTop) {
  std::string png, error;
  ASSERT_TRUE(EncodePng8(3, 2, 1, {1, 2, 3, 4, 5, 6}, &png, &error)) << error;
  const Decoded d = Decode(png);
  EXPECT_EQ(d.chunk_types, (std::vector<std::string>{"IHDR", "IDAT", "IEND"}));
  EXPECT_EQ(d.width, 3u);
  EXPECT_EQ(d.height, 2u);
  EXPECT_EQ(d.bit_depth, 8);
  EXPECT_EQ(d.color_type, 0);
  EXPECT_EQ(d.rows, std::string("\0\1\2\3\0\4\5\6", 8));
}

TEST(PngImage, RgbKeepsItsChannelOrder) {
  std::string png, error;
  ASSERT_TRUE(EncodePng8(2, 1, 3, {255, 0, 0, 0, 0, 255}, &png, &error)) << error;
  const Decoded d = Decode(png);
  EXPECT_EQ(d.color_type, 2);
  EXPECT_EQ(d.rows, std::string("\0\xff\0\0\0\0\xff", 7));
}

TEST(PngImage, SixteenBitSamplesAreMostSignificantByteFirst) {
  std::string png, error;
  ASSERT_TRUE(EncodePng16(2, 1, {0x1234, 65535}, &png, &error)) << error;
  const Decoded d = Decode(png);
  EXPECT_EQ(d.bit_depth, 16);
  EXPECT_EQ(d.color_type, 0);
  EXPECT_EQ(d.rows, std::string("\0\x12\x34\xff\xff", 5));
}

TEST(PngImage, InconsistentSizesAreErrors) {
  std::string png, error;
  EXPECT_FALSE(EncodePng8(2, 2, 1, {1, 2, 3}, &png, &error));
  EXPECT_NE(error.find("3 samples for a 2x2 image"), std::string::npos) << error;
  EXPECT_FALSE(EncodePng8(1, 1, 2, {1, 2}, &png, &error));
  EXPECT_FALSE(EncodePng16(0, 1, {}, &png, &error));
}

}  // namespace
}  // namespace testbed::hal
