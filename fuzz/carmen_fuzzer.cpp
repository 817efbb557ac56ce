// libFuzzer target: the CARMEN log reader (hal/carmen_log.hpp) on arbitrary text.
//
// Checks beyond "no crash, no sanitizer report": the reader's promise that it never fails (every
// problem is a warning), one scan_odometry and scan_poses entry per scan, and that what it read
// can be written back (FormatCarmenLog accepts every log the reader produces, since it produces no
// NaN or -inf ranges) and read again into as many scans without a warning; and that the streaming
// reader (hal/carmen_stream.hpp, what the mapping runs use) hands out the same laser messages in
// the same order, with the same counts, and finite odometry stamped at each scan (its
// interpolation differs from the whole-log reader's only where ODOM messages are out of stamp
// order or beyond its window).
//
// The reader's line limit is 16 KiB here instead of the 1 MiB default: inputs (-max_len 64 KiB)
// then reach the too-long-line path too, and the reader's line buffer stays small (a 1 MiB buffer
// costs an mmap per parse under AddressSanitizer: 6.5 ms, 40 times the rest of an execution).
#include <algorithm>
#include <cmath>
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

  std::istringstream streamed(std::string(reinterpret_cast<const char*>(data), size));
  testbed::hal::CarmenStream stream(&streamed, "fuzz.log", options);
  testbed::hal::CarmenScan scan;
  std::size_t n = 0;
  while (stream.Next(&scan) == testbed::hal::ReadStatus::kOk) {
    Check(n < log.scans.size(), "the stream hands out no more scans than the log holds");
    Check(scan.scan.stamp_ns == log.scans[n].stamp_ns && scan.scan.ranges == log.scans[n].ranges,
          "the stream hands out the log's scans in file order");
    Check(scan.pose.x == log.scan_poses[n].x && scan.pose.theta == log.scan_poses[n].theta,
          "the stream hands out the messages' poses");
    const testbed::slam::Pose2& o = scan.odometry.pose;
    Check(scan.odometry.stamp_ns == scan.scan.stamp_ns, "the stream's odometry is at the scan");
    Check(std::isfinite(o.x) && std::isfinite(o.y) && std::isfinite(o.theta),
          "the stream's odometry is finite");
    ++n;
  }
  Check(n == log.scans.size(), "the stream hands out every scan");
  Check(stream.malformed_lines() == log.malformed_lines && stream.lines() == log.lines,
        "the stream counts lines as the whole-log reader");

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
