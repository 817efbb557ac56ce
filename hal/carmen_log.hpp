// CARMEN robot logs (text, one message a line; see /work/shared/datasets/README.md): a reader for
// the laser and odometry messages the SLAM needs, and a writer for the benchmark cases `testbed
// corrupt` builds.
//
// Read:
//   FLASER n r_1..r_n x y theta odom_x odom_y odom_theta timestamp hostname logger_timestamp
//     n beams spanning 180 degrees counter-clockwise from -90 degrees: the increment is pi/(n-1)
//     for an odd n (both ends included: 181, 361) and pi/n for an even n (180, 360), as CARMEN and
//     GMapping's log reader lay them out. A range of 0 or >= flaser_max_range is "no return" (+inf,
//     REP 117).
//   ROBOTLASER1 type start_angle fov resolution max_range accuracy remission_mode n r_1..r_n
//     m e_1..e_m laser_x laser_y laser_theta robot_x robot_y robot_theta tv rv fwd_safety
//     side_safety turn_axis timestamp hostname logger_timestamp A range of 0 or >= its own
//     max_range is "no return". The sensor pose on the base is robot_pose^-1 * laser_pose.
//   ODOM x y theta tv rv accel timestamp hostname logger_timestamp
// Comment lines ('#') and blank lines are skipped, other message types (PARAM, SYNC, NEFF,
// RAWLASER*,
// ...) are skipped and counted, malformed lines are skipped with a warning "file:line: ...".
// PARAM robot_frontlaser_offset is not applied: in the logs we use, the FLASER pose triples are the
// laser's own poses (both triples are equal in the corrected logs), so the scans are taken at the
// pose.
#pragma once

#include <cstddef>
#include <iosfwd>
#include <string>
#include <vector>

#include "hal/carmen_stream.hpp"
#include "slam/pose2.hpp"
#include "slam/sensor_data.hpp"

namespace testbed::hal {

/// What a CARMEN log holds, in file order. scans, scan_odometry and scan_poses have one entry per
/// laser message (FLASER or ROBOTLASER1).
struct CarmenLog {
  std::vector<slam::LaserScan> scans;
  /// The odometry at each scan, stamp = the scan's: ODOM messages interpolated to it where they
  /// bracket it (CarmenReadOptions), else the FLASER odom triple or ROBOTLASER1 robot pose.
  std::vector<slam::OdometryReading> scan_odometry;
  /// The message's first pose triple (FLASER x y theta, ROBOTLASER1 laser pose); in a
  /// *-corrected.log these are the corrected poses, i.e. the ground truth.
  std::vector<slam::Pose2> scan_poses;
  /// ODOM messages.
  std::vector<slam::OdometryReading> odometry;
  /// "file:line: what was expected" for the first CarmenStream::kMaxKeptWarnings malformed lines
  /// (each was skipped); malformed_lines counts them all.
  std::vector<std::string> warnings;
  std::size_t malformed_lines = 0;
  std::size_t lines = 0;             ///< lines read
  std::size_t skipped_messages = 0;  ///< well-formed lines of message types the reader ignores
};

/// Parses a whole log from `in` (hal/carmen_stream.hpp reads one message at a time); `name` is
/// used in warnings. Never fails: problems become warnings.
CarmenLog ParseCarmenLog(std::istream& in, const std::string& name,
                         const CarmenReadOptions& options = {});

/// Reads the log at `path`. Returns false with `*error` only if the file cannot be opened or read.
bool ReadCarmenLog(const std::string& path, CarmenLog* log, std::string* error,
                   const CarmenReadOptions& options = {});

/// Formats the laser messages of `log` (scans with scan_odometry and scan_poses; ODOM messages are
/// not written) as CARMEN text. A scan whose geometry is a FLASER's (180 degrees from -90, the
/// layout above, range_max = flaser_max_range, sensor at the base origin) becomes a FLASER line,
/// any other a ROBOTLASER1 line (its laser pose = odometry * sensor_pose, robot pose = odometry;
/// scan_poses are not written). No-return (+inf) ranges are written as the sensor's max range.
/// Returns false with
/// `*error` if a scan holds NaN or -inf (CARMEN cannot encode them) or the vectors differ in size.
bool FormatCarmenLog(const CarmenLog& log, std::string* text, std::string* error,
                     const CarmenReadOptions& options = {});

/// FormatCarmenLog, then written atomically to `path`.
bool WriteCarmenLog(const std::string& path, const CarmenLog& log, std::string* error,
                    const CarmenReadOptions& options = {});

}  // namespace testbed::hal
