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

std::vector<std::string_view> SplitFields(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    const std::size_t start = i;
    while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    if (i > start) fields.push_back(line.substr(start, i - start));
  }
  return fields;
}

// Reads the next line (without its newline) into `*buffer`, viewed by `*line`; a line longer than
// buffer->size() - 2 bytes is skipped to its end with `*too_long` set. False at the end.
bool ReadBoundedLine(std::istream& in, std::vector<char>* buffer, std::string_view* line,
                     bool* too_long) {
  *too_long = false;
  in.getline(buffer->data(), static_cast<std::streamsize>(buffer->size() - 1));
  const std::streamsize n = in.gcount();
  if (in.bad() || (n == 0 && in.fail())) return false;  // the end (or an I/O error)
  if (in.fail() && !in.eof()) {                         // no newline within the buffer: too long
    in.clear();
    in.ignore(std::numeric_limits<std::streamsize>::max(), '\n');
    *too_long = true;
    *line = {};
    return true;
  }
  // gcount counts the newline when there was one (not at the end of the file).
  const std::size_t length = static_cast<std::size_t>(n) - (in.eof() ? 0 : 1);
  *line = std::string_view(buffer->data(), length);
  if (in.eof()) in.clear(std::ios::eofbit);
  return true;
}

// Parses one message line; on a problem sets `*what` to what was expected and returns false.
class LineParser {
 public:
  LineParser(const std::vector<std::string_view>& f, std::string* what) : f_(f), what_(what) {}

  bool Double(std::size_t i, const char* name, double* out) {
    if (i >= f_.size() || !ParseFiniteDouble(f_[i], out)) return Fail(i, name, "a number");
    return true;
  }
  bool Count(std::size_t i, const char* name, int* out) {
    long long v = 0;
    if (i >= f_.size() || !ParseInt(f_[i], &v) || v < 0 || v > 100000)
      return Fail(i, name, "a count in [0, 100000]");
    *out = static_cast<int>(v);
    return true;
  }
  bool Stamp(std::size_t i, std::int64_t* ns) {
    if (i >= f_.size() || !ParseSecondsToNs(f_[i], ns)) return Fail(i, "timestamp", "seconds");
    return true;
  }
  bool Pose(std::size_t i, const char* name, slam::Pose2* p) {
    return Double(i, name, &p->x) && Double(i + 1, name, &p->y) && Double(i + 2, name, &p->theta);
  }
  // Ranges f_[i, i + n): 0 or >= max_range -> +inf (REP 117); negative is malformed.
  bool Ranges(std::size_t i, int n, double max_range, std::vector<float>* out) {
    out->resize(static_cast<std::size_t>(n));
    for (int k = 0; k < n; ++k) {
      double r = 0.0;
      if (!Double(i + static_cast<std::size_t>(k), "range", &r)) return false;
      if (r < 0.0) return Fail(i + static_cast<std::size_t>(k), "range", "a range >= 0");
      (*out)[static_cast<std::size_t>(k)] =
          (r == 0.0 || r >= max_range) ? kNoReturn : static_cast<float>(r);
    }
    return true;
  }
  // The message ends with timestamp [hostname [logger_timestamp]] starting at field i.
  bool Tail(std::size_t i, std::int64_t* ns) {
    if (f_.size() < i + 1 || f_.size() > i + 3) {
      std::ostringstream m;
      m << f_[0] << ": expected " << i + 1 << " to " << i + 3
        << " fields (from the beam count), got " << f_.size();
      *what_ = m.str();
      return false;
    }
    return Stamp(i, ns);
  }

 private:
  bool Fail(std::size_t i, const char* name, const char* expected) {
    std::ostringstream m;
    m << f_[0] << ": field " << i + 1 << " (" << name << "): expected " << expected << ", got ";
    if (i < f_.size()) {
      m << "'" << f_[i] << "'";
    } else {
      m << "end of line (" << f_.size() << " fields)";
    }
    *what_ = m.str();
    return false;
  }
  const std::vector<std::string_view>& f_;
  std::string* what_;
};

bool ParseFlaser(const std::vector<std::string_view>& f, const CarmenReadOptions& options,
                 CarmenLog* log, std::string* what) {
  LineParser p(f, what);
  int n = 0;
  if (!p.Count(1, "number of readings", &n)) return false;
  if (n < 2) {
    *what = "FLASER: expected at least 2 readings, got " + std::to_string(n);
    return false;
  }
  const std::size_t at = 2 + static_cast<std::size_t>(n);
  slam::LaserScan scan;
  slam::Pose2 pose, odom;
  std::int64_t stamp = 0;
  if (!p.Ranges(2, n, options.flaser_max_range, &scan.ranges) || !p.Pose(at, "x y theta", &pose) ||
      !p.Pose(at + 3, "odom_x odom_y odom_theta", &odom) || !p.Tail(at + 6, &stamp))
    return false;
  scan.stamp_ns = stamp;
  scan.angle_increment = FlaserAngleIncrement(n);
  scan.angle_min = -M_PI / 2.0;
  scan.range_min = 0.0;
  scan.range_max = options.flaser_max_range;
  log->scans.push_back(std::move(scan));
  log->scan_odometry.push_back({stamp, odom});
  log->scan_poses.push_back(pose);
  return true;
}

bool ParseRobotLaser(const std::vector<std::string_view>& f, CarmenLog* log, std::string* what) {
  LineParser p(f, what);
  double start = 0, fov = 0, res = 0, max_range = 0, accuracy = 0, laser_type = 0, mode = 0;
  int n = 0, m = 0;
  if (!p.Double(1, "laser_type", &laser_type) || !p.Double(2, "start_angle", &start) ||
      !p.Double(3, "field_of_view", &fov) || !p.Double(4, "angular_resolution", &res) ||
      !p.Double(5, "maximum_range", &max_range) || !p.Double(6, "accuracy", &accuracy) ||
      !p.Double(7, "remission_mode", &mode) || !p.Count(8, "num_readings", &n))
    return false;
  if (res <= 0.0 || max_range <= 0.0) {
    *what = "ROBOTLASER1: expected angular_resolution > 0 and maximum_range > 0";
    return false;
  }
  slam::LaserScan scan;
  if (!p.Ranges(9, n, max_range, &scan.ranges)) return false;
  const std::size_t rem = 9 + static_cast<std::size_t>(n);
  if (!p.Count(rem, "num_remissions", &m)) return false;
  const std::size_t at = rem + 1 + static_cast<std::size_t>(m);
  slam::Pose2 laser, robot;
  double ignored = 0.0;
  std::int64_t stamp = 0;
  if (!p.Pose(at, "laser_pose", &laser) || !p.Pose(at + 3, "robot_pose", &robot)) return false;
  for (std::size_t k = at + 6; k < at + 11; ++k) {
    if (!p.Double(k, "tv rv forward_safety side_safety turn_axis", &ignored)) return false;
  }
  if (!p.Tail(at + 11, &stamp)) return false;
  scan.stamp_ns = stamp;
  scan.angle_min = start;
  scan.angle_increment = res;
  scan.range_min = 0.0;
  scan.range_max = max_range;
  scan.sensor_pose = slam::Between(robot, laser);
  log->scans.push_back(std::move(scan));
  log->scan_odometry.push_back({stamp, robot});
  log->scan_poses.push_back(laser);
  return true;
}

bool ParseOdom(const std::vector<std::string_view>& f, CarmenLog* log, std::string* what) {
  LineParser p(f, what);
  slam::Pose2 pose;
  double ignored = 0.0;
  std::int64_t stamp = 0;
  if (!p.Pose(1, "x y theta", &pose) || !p.Double(4, "tv", &ignored) ||
      !p.Double(5, "rv", &ignored) || !p.Double(6, "accel", &ignored) || !p.Tail(7, &stamp))
    return false;
  log->odometry.push_back({stamp, pose});
  return true;
}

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

double FlaserAngleIncrement(int n) { return n % 2 == 1 ? M_PI / (n - 1) : M_PI / n; }

CarmenLog ParseCarmenLog(std::istream& in, const std::string& name,
                         const CarmenReadOptions& options) {
  CarmenLog log;
  std::string what;
  std::vector<char> buffer(options.max_line_bytes + 2);
  std::string_view line;
  bool too_long = false;
  while (ReadBoundedLine(in, &buffer, &line, &too_long)) {
    ++log.lines;
    if (too_long) {
      log.warnings.push_back(name + ":" + std::to_string(log.lines) + ": line longer than " +
                             std::to_string(options.max_line_bytes) + " bytes: skipped");
      continue;
    }
    const std::vector<std::string_view> f = SplitFields(line);
    if (f.empty() || f[0][0] == '#') continue;
    bool ok = true;
    if (f[0] == "FLASER") {
      ok = ParseFlaser(f, options, &log, &what);
    } else if (f[0] == "ROBOTLASER1") {
      ok = ParseRobotLaser(f, &log, &what);
    } else if (f[0] == "ODOM") {
      ok = ParseOdom(f, &log, &what);
    } else {
      ++log.skipped_messages;
    }
    if (!ok) log.warnings.push_back(name + ":" + std::to_string(log.lines) + ": " + what);
  }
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
