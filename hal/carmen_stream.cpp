#include "hal/carmen_stream.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <istream>
#include <limits>
#include <sstream>
#include <string_view>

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
                 CarmenScan* out, std::string* what) {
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
  out->scan = std::move(scan);
  out->odometry = {stamp, odom};
  out->pose = pose;
  return true;
}

bool ParseRobotLaser(const std::vector<std::string_view>& f, CarmenScan* out, std::string* what) {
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
  out->scan = std::move(scan);
  out->odometry = {stamp, robot};
  out->pose = laser;
  return true;
}

bool ParseOdom(const std::vector<std::string_view>& f, slam::OdometryReading* out,
               std::string* what) {
  LineParser p(f, what);
  slam::Pose2 pose;
  double ignored = 0.0;
  std::int64_t stamp = 0;
  if (!p.Pose(1, "x y theta", &pose) || !p.Double(4, "tv", &ignored) ||
      !p.Double(5, "rv", &ignored) || !p.Double(6, "accel", &ignored) || !p.Tail(7, &stamp))
    return false;
  *out = {stamp, pose};
  return true;
}

}  // namespace

double FlaserAngleIncrement(int n) { return n % 2 == 1 ? M_PI / (n - 1) : M_PI / n; }

CarmenStream::CarmenStream(std::istream* in, std::string name, const CarmenReadOptions& options)
    : in_(in),
      name_(std::move(name)),
      options_(options),
      max_gap_ns_(options.odom_interpolation_max_gap_s > 0.0
                      ? static_cast<std::int64_t>(options.odom_interpolation_max_gap_s * 1e9)
                      : 0),
      buffer_(options.max_line_bytes + 2) {}

ReadStatus CarmenStream::Next(CarmenScan* out) {
  for (;;) {
    if (!held_.empty() && (end_ || HeadReady())) {
      Release(out);
      return ReadStatus::kOk;
    }
    if (end_) return error_.empty() ? ReadStatus::kEndOfStream : ReadStatus::kError;
    end_ = !ReadLine();
  }
}

// The bracket of the oldest held scan is known (see the header), or too many are held.
bool CarmenStream::HeadReady() const {
  if (max_gap_ns_ <= 0 || held_.size() > kMaxHeldScans) return true;
  const std::int64_t t = held_.front().scan.stamp_ns;
  if (latest_odometry_ns_ && *latest_odometry_ns_ >= t) return true;
  // Unsigned: stamps of opposite signs can be further apart than int64 holds. A scan is held, so
  // a laser stamp was read.
  return *latest_scan_ns_ > t &&
         static_cast<std::uint64_t>(*latest_scan_ns_) - static_cast<std::uint64_t>(t) >
             static_cast<std::uint64_t>(max_gap_ns_);
}

void CarmenStream::Release(CarmenScan* out) {
  *out = std::move(held_.front());
  held_.pop_front();
  slam::Pose2 pose;
  if (max_gap_ns_ > 0 && InterpolatePose(odometry_window_, out->scan.stamp_ns, max_gap_ns_, &pose))
    out->odometry.pose = pose;
}

bool CarmenStream::ReadLine() {
  std::string_view line;
  bool too_long = false;
  if (!ReadBoundedLine(*in_, &buffer_, &line, &too_long)) {
    if (in_->bad()) error_ = name_ + ": read error after line " + std::to_string(lines_);
    return false;
  }
  ++lines_;
  std::string what;
  bool ok = true;
  if (too_long) {
    ok = false;
    what = "line longer than " + std::to_string(options_.max_line_bytes) + " bytes: skipped";
  } else {
    const std::vector<std::string_view> f = SplitFields(line);
    if (f.empty() || f[0][0] == '#') return true;
    if (f[0] == "FLASER" || f[0] == "ROBOTLASER1") {
      CarmenScan scan;
      ok = f[0] == "FLASER" ? ParseFlaser(f, options_, &scan, &what)
                            : ParseRobotLaser(f, &scan, &what);
      if (ok) {
        latest_scan_ns_ =
            std::max(latest_scan_ns_.value_or(scan.scan.stamp_ns), scan.scan.stamp_ns);
        held_.push_back(std::move(scan));
      }
    } else if (f[0] == "ODOM") {
      slam::OdometryReading odom;
      ok = ParseOdom(f, &odom, &what);
      if (ok) AddOdometry(odom);
    } else {
      ++skipped_messages_;
    }
  }
  if (!ok) {
    ++malformed_lines_;
    if (warnings_.size() < kMaxKeptWarnings)
      warnings_.push_back(name_ + ":" + std::to_string(lines_) + ": " + what);
  }
  return true;
}

void CarmenStream::AddOdometry(const slam::OdometryReading& odom) {
  if (on_odometry_) on_odometry_(odom);
  latest_odometry_ns_ = std::max(latest_odometry_ns_.value_or(odom.stamp_ns), odom.stamp_ns);
  if (max_gap_ns_ <= 0) return;
  // After every message of an equal stamp: the order a stable sort of the whole log gives.
  const auto at =
      std::upper_bound(odometry_window_.begin(), odometry_window_.end(), odom.stamp_ns,
                       [](std::int64_t t, const slam::StampedPose& p) { return t < p.stamp_ns; });
  odometry_window_.insert(at, {odom.stamp_ns, odom.pose});
  if (odometry_window_.size() > kOdometryWindow) odometry_window_.erase(odometry_window_.begin());
}

}  // namespace testbed::hal
