// PNG encoding (ISO/IEC 15948) of 8-bit gray or RGB and 16-bit gray images, with zlib: the run
// report and `testbed render`'s images. Written here, not with OpenCV's codecs, whose library loads
// about 140 shared libraries (GDAL among them) at every start of the program for three images.
// Rows unfiltered (filter type 0), no interlace, no ancillary chunks.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace testbed::hal {

/// The PNG bytes of an 8-bit image `width` x `height` (> 0) with `channels` 1 (gray) or 3 (RGB,
/// in that order), `samples` row-major from the top row, channels interleaved (width x height x
/// channels of them). Returns false with `*error` on inconsistent sizes (or a zlib failure).
bool EncodePng8(int width, int height, int channels, const std::vector<std::uint8_t>& samples,
                std::string* png, std::string* error);

/// The PNG bytes of a 16-bit gray image, `samples` row-major from the top row (width x height).
bool EncodePng16(int width, int height, const std::vector<std::uint16_t>& samples, std::string* png,
                 std::string* error);

}  // namespace testbed::hal
