// A CARMEN log read one message at a time (the formats are in hal/carmen_log.hpp): memory is one
// line (at most max_line_bytes) plus a short window, whatever the log's length, so a log can be
// mapped while it is written (a pipe, a FIFO) and a run that hangs on its input still has the
// scans before.
//
// Odometry at a scan's stamp: a laser message carries the odometry the logger last had (FLASER's
// odom triple, ROBOTLASER1's robot pose), which lags the laser. Where ODOM messages at most
// odom_interpolation_max_gap_s apart bracket the scan's stamp, the scan's odometry is theirs
// interpolated to it. The stream therefore holds a scan back until the bracket is known: an ODOM
// message stamped at or after the scan was read, or a laser message stamped more than the gap
// after it (the logs interleave messages in time order), or the end of the log; at most
// kMaxHeldScans are held. The last kOdometryWindow ODOM messages are kept, in stamp order. For a
// log whose ODOM messages are in stamp order this is what interpolating over all of them gives
// (ParseCarmenLog does that, for the tools that need the whole log).
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "hal/devices.hpp"
#include "slam/pose2.hpp"
#include "slam/sensor_data.hpp"

namespace testbed::hal {

struct CarmenReadOptions {
  double flaser_max_range =
      80.0;  ///< metres: FLASER ranges at or above this are "no return" (SICK)
  /// Seconds: where two ODOM messages at most this far apart bracket a scan's stamp, the scan's
  /// odometry is theirs interpolated to that stamp, not the laser message's triple (which is the
  /// odometry the logger last had: laser-odometry latency). 0 = always the triple.
  double odom_interpolation_max_gap_s = 0.5;
  /// Bytes: a longer line is skipped with a warning, never held in memory (a laser message of
  /// 1081 beams with remissions is about 20 kB; a corrupt log can hold one line of gigabytes).
  std::size_t max_line_bytes = 1 << 20;
};

/// One laser message (FLASER or ROBOTLASER1).
struct CarmenScan {
  slam::LaserScan scan;
  /// The odometry at the scan's stamp (see above); stamp = the scan's.
  slam::OdometryReading odometry;
  /// The message's first pose triple (FLASER x y theta, ROBOTLASER1 laser pose); in a
  /// *-corrected.log these are the corrected poses, i.e. the ground truth.
  slam::Pose2 pose;
};

/// The FLASER beam increment for `n` beams over 180 degrees (hal/carmen_log.hpp), radians.
double FlaserAngleIncrement(int n);

class CarmenStream {
 public:
  static constexpr std::size_t kMaxHeldScans = 256;
  static constexpr std::size_t kOdometryWindow = 4096;
  /// Warnings kept as text (the count of malformed lines goes on: malformed_lines()).
  static constexpr std::size_t kMaxKeptWarnings = 100;

  /// Reads from `in` (which must outlive the stream); `name` prefixes warnings ("name:line: ...").
  CarmenStream(std::istream* in, std::string name, const CarmenReadOptions& options = {});

  /// kOk with the next laser message in file order; kEndOfStream at the end of the log; kError on
  /// an I/O error (error() says where).
  ReadStatus Next(CarmenScan* out);
  /// Called with every well-formed ODOM message as it is read (may be empty).
  void OnOdometry(std::function<void(const slam::OdometryReading&)> f) {
    on_odometry_ = std::move(f);
  }

  const std::string& error() const { return error_; }
  /// "name:line: what was expected" for the first kMaxKeptWarnings malformed lines (skipped).
  const std::vector<std::string>& warnings() const { return warnings_; }
  std::size_t malformed_lines() const { return malformed_lines_; }
  std::size_t lines() const { return lines_; }  ///< lines read so far
  /// Well-formed lines of message types the reader ignores (PARAM, SYNC, ...).
  std::size_t skipped_messages() const { return skipped_messages_; }

 private:
  bool ReadLine();  // one line parsed; false at the end or on an I/O error
  bool HeadReady() const;
  void Release(CarmenScan* out);
  void AddOdometry(const slam::OdometryReading& odom);

  std::istream* in_;
  std::string name_;
  CarmenReadOptions options_;
  std::int64_t max_gap_ns_;
  std::vector<char> buffer_;
  std::deque<CarmenScan> held_;
  std::vector<slam::StampedPose> odometry_window_;  // ODOM messages, sorted by stamp
  std::optional<std::int64_t> latest_odometry_ns_;  // the largest ODOM stamp read
  std::optional<std::int64_t> latest_scan_ns_;      // the largest laser stamp read
  bool end_ = false;
  std::function<void(const slam::OdometryReading&)> on_odometry_;
  std::string error_;
  std::vector<std::string> warnings_;
  std::size_t malformed_lines_ = 0, lines_ = 0, skipped_messages_ = 0;
};

}  // namespace testbed::hal
