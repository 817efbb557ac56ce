// libFuzzer target: the CARMEN log reader (hal/carmen_log.hpp) on arbitrary text.
//
// Checks beyond "no crash, no sanitizer report": the reader's promise that it never fails (every
// problem is a warning), one scan_odometry and scan_poses entry per scan, and that what it read
// can be written back (FormatCarmenLog accepts every log the reader produces, since it produces no
// NaN or -inf ranges) and read again into as many scans without a warning.
//
// The reader's line limit is 16 KiB here instead of the 1 MiB default: inputs (-max_len 64 KiB)
// then reach the too-long-line path too, and the reader's line buffer stays small (a 1 MiB buffer
// costs an mmap per parse under AddressSanitizer: 6.5 ms, 40 times the rest of an execution).
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>

#include "fuzz/check.hpp"
#include "hal/carmen_log.hpp"

using testbed::fuzz::Check;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using testbed::hal::CarmenLog;
  testbed::hal::CarmenReadOptions options;
  options.max_line_bytes = 16 * 1024;
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  const CarmenLog log = testbed::hal::ParseCarmenLog(in, "fuzz.log", options);
  Check(log.scan_odometry.size() == log.scans.size(), "one scan_odometry per scan");
  Check(log.scan_poses.size() == log.scans.size(), "one scan_pose per scan");

  std::string text, error;
  Check(testbed::hal::FormatCarmenLog(log, &text, &error, options),
        "the writer accepts what was read");
  // Written lines can be longer than the lines read (a no-return "0" is written as the maximum
  // range): the reread's limit is the longest written line, the property is about the format.
  testbed::hal::CarmenReadOptions reread_options = options;
  for (std::size_t start = 0, end; start < text.size(); start = end + 1) {
    end = std::min(text.find('\n', start), text.size());
    reread_options.max_line_bytes = std::max(reread_options.max_line_bytes, end - start);
  }
  std::istringstream again(text);
  const CarmenLog reread = testbed::hal::ParseCarmenLog(again, "rewritten.log", reread_options);
  if (!reread.warnings.empty()) std::fprintf(stderr, "%s\n", reread.warnings.front().c_str());
  Check(reread.warnings.empty(), "what the writer wrote reads back without a warning");
  Check(reread.scans.size() == log.scans.size(), "what the writer wrote reads back as many scans");
  return 0;
}
