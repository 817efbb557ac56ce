#include "hal/carmen_log.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <string_view>

#include "hal/atomic_file.hpp"
#include "hal/pose_interpolation.hpp"
#include "hal/text_number.hpp"

namespace testbed::hal {
namespace {

constexpr float kNoReturn = std::numeric_limits<float>::infinity();

bool IsFlaserGeometry(const slam::LaserScan& s, const CarmenReadOptions& options) {
  const int n = static_cast<int>(s.ranges.size());
  return n >= 2 && std::fabs(s.angle_min + M_PI / 2.0) < 1e-9 &&
         std::fabs(s.angle_increment - FlaserAngleIncrement(n)) < 1e-9 &&
         s.range_max == options.flaser_max_range && s.sensor_pose.x == 0.0 &&
         s.sensor_pose.y == 0.0 && s.sensor_pose.theta == 0.0;
}

void AppendRanges(const slam::LaserScan& s, std::string* out) {
  const std::string no_return = FormatDouble(s.range_max);
  for (const float r : s.ranges) {
    *out += ' ';
    *out += std::isinf(r) ? no_return : FormatFloat(r);
  }
}

void AppendPose(const slam::Pose2& p, std::string* out) {
  *out += ' ' + FormatDouble(p.x) + ' ' + FormatDouble(p.y) + ' ' + FormatDouble(p.theta);
}

// The ODOM messages (in stamp order) interpolated to each scan's stamp where two at most
// `max_gap_s` apart bracket it; the laser message's own triple elsewhere.
void InterpolateScanOdometry(double max_gap_s, CarmenLog* log) {
  if (max_gap_s <= 0.0 || log->odometry.size() < 2) return;
  std::vector<slam::StampedPose> odom;
  for (const slam::OdometryReading& o : log->odometry) odom.push_back({o.stamp_ns, o.pose});
  std::stable_sort(odom.begin(), odom.end(),
                   [](const slam::StampedPose& a, const slam::StampedPose& b) {
                     return a.stamp_ns < b.stamp_ns;
                   });
  const auto max_gap_ns = static_cast<std::int64_t>(max_gap_s * 1e9);
  for (slam::OdometryReading& r : log->scan_odometry) {
    slam::Pose2 pose;
    if (InterpolatePose(odom, r.stamp_ns, max_gap_ns, &pose)) r.pose = pose;
  }
}

}  // namespace

CarmenLog ParseCarmenLog(std::istream& in, const std::string& name,
                         const CarmenReadOptions& options) {
  // Every ODOM message of the log is known here: interpolate over all of them (in stamp order)
  // rather than the stream's window, for logs whose messages are not in time order.
  CarmenReadOptions read = options;
  read.odom_interpolation_max_gap_s = 0.0;
  CarmenStream stream(&in, name, read);
  CarmenLog log;
  stream.OnOdometry([&log](const slam::OdometryReading& o) { log.odometry.push_back(o); });
  CarmenScan scan;
  while (stream.Next(&scan) == ReadStatus::kOk) {
    log.scans.push_back(std::move(scan.scan));
    log.scan_odometry.push_back(scan.odometry);
    log.scan_poses.push_back(scan.pose);
  }
  log.warnings = stream.warnings();
  log.malformed_lines = stream.malformed_lines();
  log.lines = stream.lines();
  log.skipped_messages = stream.skipped_messages();
  InterpolateScanOdometry(options.odom_interpolation_max_gap_s, &log);
  return log;
}

bool ReadCarmenLog(const std::string& path, CarmenLog* log, std::string* error,
                   const CarmenReadOptions& options) {
  std::ifstream in(path);
  if (!in) {
    *error = path + ": cannot open the CARMEN log";
    return false;
  }
  *log = ParseCarmenLog(in, path, options);
  if (in.bad()) {
    *error = path + ": read error after line " + std::to_string(log->lines);
    return false;
  }
  return true;
}

bool FormatCarmenLog(const CarmenLog& log, std::string* text, std::string* error,
                     const CarmenReadOptions& options) {
  if (log.scan_odometry.size() != log.scans.size() || log.scan_poses.size() != log.scans.size()) {
    *error = "CARMEN writer: scans, scan_odometry and scan_poses differ in size";
    return false;
  }
  std::string out = "# written by testbed (hal/carmen_log.cpp)\n";
  for (std::size_t i = 0; i < log.scans.size(); ++i) {
    const slam::LaserScan& s = log.scans[i];
    for (const float r : s.ranges) {
      if (std::isnan(r) || r == -kNoReturn) {
        *error = "CARMEN writer: scan " + std::to_string(i) +
                 " holds NaN or -inf ranges, which CARMEN cannot encode";
        return false;
      }
    }
    const std::string stamp = FormatNsAsSeconds(s.stamp_ns);
    if (IsFlaserGeometry(s, options)) {
      out += "FLASER " + std::to_string(s.ranges.size());
      AppendRanges(s, &out);
      AppendPose(log.scan_poses[i], &out);
      AppendPose(log.scan_odometry[i].pose, &out);
    } else {
      // type 0, accuracy 0, remission mode 0: fields the reader does not use.
      const double fov = s.angle_increment * static_cast<double>(s.ranges.size() - 1);
      out += "ROBOTLASER1 0 " + FormatDouble(s.angle_min) + ' ' + FormatDouble(fov) + ' ' +
             FormatDouble(s.angle_increment) + ' ' + FormatDouble(s.range_max) + " 0 0 " +
             std::to_string(s.ranges.size());
      AppendRanges(s, &out);
      out += " 0";
      // The laser pose must agree with the sensor pose on the base for the reader to recover it.
      const slam::Pose2& odom = log.scan_odometry[i].pose;
      const bool at_base = s.sensor_pose.x == 0.0 && s.sensor_pose.y == 0.0 &&
                           s.sensor_pose.theta == 0.0;  // then write the pose bit for bit
      AppendPose(at_base ? odom : slam::Compose(odom, s.sensor_pose), &out);
      AppendPose(log.scan_odometry[i].pose, &out);
      out += " 0 0 0 0 0";
    }
    out += ' ' + stamp + " testbed " + stamp + '\n';
  }
  *text = std::move(out);
  return true;
}

bool WriteCarmenLog(const std::string& path, const CarmenLog& log, std::string* error,
                    const CarmenReadOptions& options) {
  std::string text;
  return FormatCarmenLog(log, &text, error, options) && WriteFileAtomically(path, text, error);
}

}  // namespace testbed::hal
