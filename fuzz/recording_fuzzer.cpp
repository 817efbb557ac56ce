// libFuzzer target: decoding testbed recordings (hal/recording.hpp, docs/RECORDING.md).
//
// Each input is used twice:
//  1. as a whole recording file, read with RecordingReader::Open and Next until the end record or
//     an error. The reader only opens paths, so the bytes go to an in-memory file (memfd) opened
//     through /proc/self/fd: no disk I/O per execution.
//  2. as delta-coded depth rows for hal::codec::DecodeDepthRows (the first two bytes pick the
//     frame's size), checked by a round trip: pixels decoded, encoded again and decoded again are
//     the same.
#include <sys/mman.h>
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "fuzz/check.hpp"
#include "hal/recording.hpp"
#include "hal/recording_codec.hpp"

namespace {

using testbed::fuzz::Check;

// The in-memory file holding the current input; created once per process.
const std::string& InputPath(const std::uint8_t* data, std::size_t size) {
  static const int fd = memfd_create("recording_fuzzer", 0);
  static const std::string path = "/proc/self/fd/" + std::to_string(fd);
  Check(fd >= 0, "memfd_create works");
  Check(ftruncate(fd, 0) == 0, "ftruncate works");
  Check(pwrite(fd, data, size, 0) == static_cast<ssize_t>(size), "pwrite works");
  return path;
}

void ReadWholeRecording(const std::uint8_t* data, std::size_t size) {
  using namespace testbed::hal;
  std::string error;
  const std::unique_ptr<RecordingReader> reader =
      RecordingReader::Open(InputPath(data, size), &error);
  if (!reader) {
    Check(!error.empty(), "a refused file has an error message");
    return;
  }
  const CameraIntrinsics& k = reader->header().intrinsics;
  Record record;
  ReadStatus status;
  while ((status = reader->Next(&record)) == ReadStatus::kOk) {
    if (record.type == RecordType::kDepth) {
      Check(record.depth.depth_m.size() == static_cast<std::size_t>(k.width) * k.height,
            "a depth frame has the header's size");
    }
  }
  Check(status == ReadStatus::kEndOfStream || !reader->error().empty(),
        "a failed read has an error message");
}

void DecodeDepthRows(const std::uint8_t* data, std::size_t size) {
  namespace codec = testbed::hal::codec;
  if (size < 2) return;
  const int width = 1 + data[0];        // 1..256
  const int height = 1 + data[1] % 16;  // 1..16
  const std::string bytes(reinterpret_cast<const char*>(data) + 2, size - 2);
  codec::ByteReader reader(bytes);
  std::vector<float> depth;
  if (!codec::DecodeDepthRows(&reader, width, height, &depth)) return;
  Check(depth.size() == static_cast<std::size_t>(width) * height, "decoded size");
  std::vector<std::uint16_t> mm(depth.size());
  for (std::size_t i = 0; i < depth.size(); ++i) {
    Check(depth[i] >= 0.0f && depth[i] <= 65.535f, "a depth in [0, 65.535] m");
    mm[i] = static_cast<std::uint16_t>(std::lround(depth[i] * 1000.0));
  }
  std::string encoded;
  codec::EncodeDepthRows(mm, width, &encoded);
  codec::ByteReader again(encoded);
  std::vector<float> redecoded;
  Check(codec::DecodeDepthRows(&again, width, height, &redecoded) && again.left() == 0,
        "re-encoded rows decode");
  Check(redecoded == depth, "re-encoded rows decode to the same pixels");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  ReadWholeRecording(data, size);
  DecodeDepthRows(data, size);
  return 0;
}
