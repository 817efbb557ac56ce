// zlib's deflate at level 1, appended to a string: recordings' color frames (recording_codec) and
// PNG images (png_image). Level 1: both hold rendered or camera images and maps, whose filtered
// bytes compress well already at the cheapest level.
#pragma once

#include <zlib.h>

#include <cstddef>
#include <string>

namespace testbed::hal {

/// Appends the zlib stream of the `size` bytes at `data` to `*out`. False when zlib fails; `*out`
/// is then as it was.
inline bool AppendDeflated(const void* data, std::size_t size, std::string* out) {
  uLongf deflated = compressBound(static_cast<uLong>(size));
  const std::size_t start = out->size();
  out->resize(start + deflated);
  if (compress2(reinterpret_cast<Bytef*>(&(*out)[start]), &deflated,
                static_cast<const Bytef*>(data), static_cast<uLong>(size), 1) != Z_OK) {
    out->resize(start);
    return false;
  }
  out->resize(start + deflated);
  return true;
}

}  // namespace testbed::hal
