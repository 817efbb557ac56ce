#include "hal/depth_to_scan.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstring>
#include <limits>

namespace testbed::hal {
namespace {

// Each pixel becomes an integer key and a beam keeps the minimum key, which ranks the REP 117
// classes: a usable point (key = the bits of its squared range, a non-negative float, so integer
// order is float order) beats "too close" beats "too far" beats "nothing seen". Integer keys keep
// the per-pixel work branch-free, so the compiler vectorises it.
constexpr std::int32_t kTooClose = 0x7f800000;  // bits of +inf: above every finite float's bits
constexpr std::int32_t kTooFar = kTooClose + 1;
constexpr std::int32_t kNothing = kTooClose + 2;

inline std::int32_t Bits(float f) {
  std::int32_t i;
  std::memcpy(&i, &f, sizeof i);
  return i;
}

inline float FromBits(std::int32_t i) {
  float f;
  std::memcpy(&f, &i, sizeof f);
  return f;
}

// Row-major 3x3 rotation R = Rz(yaw) * Ry(pitch) * Rx(roll).
struct Rotation {
  double m[3][3];
};

Rotation MountRotation(const CameraMount& mount) {
  const double cr = std::cos(mount.roll), sr = std::sin(mount.roll);
  const double cp = std::cos(mount.pitch), sp = std::sin(mount.pitch);
  const double cy = std::cos(mount.yaw), sy = std::sin(mount.yaw);
  Rotation r;
  r.m[0][0] = cy * cp;
  r.m[0][1] = cy * sp * sr - sy * cr;
  r.m[0][2] = cy * sp * cr + sy * sr;
  r.m[1][0] = sy * cp;
  r.m[1][1] = sy * sp * sr + cy * cr;
  r.m[1][2] = sy * sp * cr - cy * sr;
  r.m[2][0] = -sp;
  r.m[2][1] = cp * sr;
  r.m[2][2] = cp * cr;
  return r;
}

// The beam's range from its minimum key (REP 117 classes, see the header).
float RangeOfKey(std::int32_t key) {
  if (key < kTooClose) return std::sqrt(FromBits(key));
  if (key == kTooClose) return -std::numeric_limits<float>::infinity();
  if (key == kTooFar) return std::numeric_limits<float>::infinity();
  return std::numeric_limits<float>::quiet_NaN();
}

}  // namespace

void CameraMountRotation(const CameraMount& mount, double rotation[9]) {
  const Rotation r = MountRotation(mount);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) rotation[3 * i + j] = r.m[i][j];
}

CameraMount CameraMountFromOpticalFrame(const double position[3], const double rotation[9]) {
  // Body axes from the optical ones: x_body = z_opt, y_body = -x_opt, z_body = -y_opt.
  double b[3][3];
  for (int i = 0; i < 3; ++i) {
    b[i][0] = rotation[3 * i + 2];
    b[i][1] = -rotation[3 * i + 0];
    b[i][2] = -rotation[3 * i + 1];
  }
  CameraMount m;
  m.x = position[0];
  m.y = position[1];
  m.z = position[2];
  m.pitch = std::asin(std::clamp(-b[2][0], -1.0, 1.0));
  m.roll = std::atan2(b[2][1], b[2][2]);
  m.yaw = std::atan2(b[1][0], b[0][0]);
  return m;
}

std::string ValidateDepthToScanOptions(const DepthToScanOptions& o) {
  if (o.beams != 0 && o.beams < 2) return "beams must be 0 (one per column) or at least 2";
  if (!(o.range_min >= 0.0)) return "range_min must be >= 0 m";
  if (!(o.range_max > o.range_min) || !std::isfinite(o.range_max))
    return "range_max must be finite and greater than range_min";
  if (o.scan_height < 1) return "scan_height must be >= 1";
  if (!(o.band_max_z > o.band_min_z)) return "band_max_z must be greater than band_min_z";
  if (o.band_row_step < 1) return "band_row_step must be >= 1";
  if (!(o.surface_window >= 0.0) || !std::isfinite(o.surface_window))
    return "surface_window must be a finite number >= 0 (1/m)";
  return "";
}

bool ParseScanMode(const std::string& text, ScanMode* mode) {
  if (text == "row") {
    *mode = ScanMode::kRow;
  } else if (text == "band") {
    *mode = ScanMode::kBand;
  } else {
    return false;
  }
  return true;
}

const char* ScanModeName(ScanMode mode) { return mode == ScanMode::kRow ? "row" : "band"; }

DepthToScan::DepthToScan(const DepthToScanOptions& options, const CameraMount& mount,
                         const CameraIntrinsics& intrinsics)
    : options_(options), intrinsics_(intrinsics) {
  assert(ValidateDepthToScanOptions(options).empty());
  assert(intrinsics.width > 1 && intrinsics.height > 0 && intrinsics.fx > 0 && intrinsics.fy > 0);
  const int w = intrinsics.width, h = intrinsics.height;
  const double fx = intrinsics.fx, fy = intrinsics.fy, cx = intrinsics.cx, cy = intrinsics.cy;

  // Field of view as depthimage_to_laserscan defines it: the bearings of columns 0 and w - 1 on the
  // optical row; column u looks at atan((cx - u) / fx) (counter-clockwise from the optical axis).
  const int beams = options.beams == 0 ? w : options.beams;
  geometry_.angle_min = std::atan((cx - (w - 1)) / fx);
  const double angle_max = std::atan(cx / fx);
  geometry_.angle_increment = (angle_max - geometry_.angle_min) / (beams - 1);
  geometry_.range_min = options.range_min;
  geometry_.range_max = options.range_max;
  geometry_.sensor_pose = {mount.x, mount.y, slam::NormalizeAngle(mount.yaw)};
  const auto beam_of = [&](double bearing) -> std::int32_t {
    const double index = (bearing - geometry_.angle_min) / geometry_.angle_increment;
    const long nearest = std::lround(index);
    // Half a beam of slack at both ends: columns 0 and w - 1 fall exactly on the first and last
    // beam.
    if (index < -0.5 || index > beams - 0.5) return -1;
    return static_cast<std::int32_t>(std::clamp(nearest, 0L, static_cast<long>(beams - 1)));
  };

  if (options.mode == ScanMode::kRow) {
    column_beam_.resize(w);
    column_range_per_depth_.resize(w);
    for (int u = 0; u < w; ++u) {
      const double x_per_z = (u - cx) / fx;
      column_beam_[u] = beam_of(std::atan(-x_per_z));
      column_range_per_depth_[u] = static_cast<float>(std::hypot(x_per_z, 1.0));
    }
    // Rows [cy - scan_height / 2, ... + scan_height), with the package's integer truncation.
    first_row_ = std::clamp(static_cast<int>(cy - options.scan_height / 2), 0, h);
    last_row_ = std::clamp(first_row_ + options.scan_height, 0, h);
    return;
  }

  const Rotation rot = MountRotation(mount);
  camera_height_ = static_cast<float>(mount.z);
  // Ray per metre of optical depth in the camera body frame: (1, -(u - cx) / fx, -(v - cy) / fy).
  const auto ray = [&](double u, double v, double out[3]) {
    const double b[3] = {1.0, -(u - cx) / fx, -(v - cy) / fy};
    for (int i = 0; i < 3; ++i)
      out[i] = rot.m[i][0] * b[0] + rot.m[i][1] * b[1] + rot.m[i][2] * b[2];
  };
  for (int i = 0; i < 3; ++i) band_du_[i] = static_cast<float>(-rot.m[i][1] / fx);
  band_row_changes_.push_back(0);
  std::vector<std::int32_t> previous;
  for (int v = 0; v < h; v += options.band_row_step) {
    BandRow row;
    row.v = v;
    double r0[3];
    ray(0.0, v, r0);
    for (int i = 0; i < 3; ++i) row.r0[i] = static_cast<float>(r0[i]);
    band_rows_.push_back(row);
    std::vector<std::int32_t> beam_of_column(w);
    for (int u = 0; u < w; ++u) {
      double r[3];
      ray(u, v, r);
      // Bearing in the scan's frame (the camera's position and yaw on the base). A ray looking
      // straight up or down has no bearing.
      const double planar = std::hypot(r[0], r[1]);
      const std::int32_t beam =
          planar < 1e-9 ? -1 : beam_of(slam::NormalizeAngle(std::atan2(r[1], r[0]) - mount.yaw));
      beam_of_column[u] = beam < 0 ? beams : beam;
      if (!previous.empty() && previous[u] != beam_of_column[u]) {
        band_changes_.push_back({u, beam_of_column[u]});
      }
    }
    if (previous.empty()) band_first_beam_ = beam_of_column;
    band_row_changes_.push_back(band_changes_.size());
    previous = std::move(beam_of_column);
  }
}

// `inside` is false for a pixel outside the height band. z's bits in (0, bits of +inf) <=> z is
// positive and finite: this rejects 0 (no measurement), NaN, infinities and negative values
// without a floating-point branch.
inline std::int32_t DepthToScan::PixelKey::operator()(float z, float r2, bool inside) const {
  // Ints, not bools: `&` keeps it branch-free, and on ints it says so (clang warns on bools).
  const int valid = int{Bits(z) > 0} & int{Bits(z) < kTooClose} & int{inside};
  const std::int32_t k = r2 < r2_min ? kTooClose : r2 > r2_max ? kTooFar : Bits(r2);
  return valid ? k : kNothing;
}

void DepthToScan::RowKeys(const DepthFrame& frame, const PixelKey& key,
                          std::vector<std::int32_t>* beam_key) const {
  const PixelKey key_of = key;  // a local copy: no store in the loop can alias it
  const int w = intrinsics_.width;
  for (int v = first_row_; v < last_row_; ++v) {
    const float* depth = frame.depth_m.data() + static_cast<size_t>(v) * w;
    for (int u = 0; u < w; ++u) {
      const float r = depth[u] * column_range_per_depth_[u];
      const std::int32_t k = key_of(depth[u], r * r, true);
      if (column_beam_[u] >= 0)
        (*beam_key)[column_beam_[u]] = std::min((*beam_key)[column_beam_[u]], k);
    }
  }
}

template <typename Pixel, typename Changed>
void DepthToScan::ForEachBandPixel(const DepthFrame& frame, const PixelKey& key,
                                   std::vector<std::int32_t>* column_beam, Pixel&& pixel,
                                   Changed&& changed) const {
  const PixelKey key_of = key;  // a local copy: no store in the loop can alias it
  const int w = intrinsics_.width;
  const float band_lo = static_cast<float>(options_.band_min_z) - camera_height_;
  const float band_hi = static_cast<float>(options_.band_max_z) - camera_height_;
  const float du0 = band_du_[0], du1 = band_du_[1], du2 = band_du_[2];
  *column_beam = band_first_beam_;
  for (size_t i = 0; i < band_rows_.size(); ++i) {
    for (size_t c = band_row_changes_[i]; c < band_row_changes_[i + 1]; ++c) {
      changed(band_changes_[c].u, band_changes_[c].beam);
      (*column_beam)[band_changes_[c].u] = band_changes_[c].beam;
    }
    const BandRow& row = band_rows_[i];
    const float* depth = frame.depth_m.data() + static_cast<size_t>(row.v) * w;
    const float a0 = row.r0[0], a1 = row.r0[1], a2 = row.r0[2];
    for (int u = 0; u < w; ++u) {
      const float z = depth[u], fu = static_cast<float>(u);
      const float rx = a0 + fu * du0, ry = a1 + fu * du1;  // ray per metre of depth, base frame
      const float dz = z * (a2 + fu * du2);                // height relative to the camera
      pixel(u, key_of(z, z * z * (rx * rx + ry * ry), (dz >= band_lo) & (dz <= band_hi)));
    }
  }
}

void DepthToScan::BandKeys(const DepthFrame& frame, const PixelKey& key_of,
                           std::vector<std::int32_t>* beam_key) const {
  const int w = intrinsics_.width;
  beam_key->push_back(kNothing);  // the extra beam: columns outside the scan
  std::vector<std::int32_t> column_beam;
  std::vector<std::int32_t> column_key(w, kNothing);
  std::int32_t* ck = column_key.data();
  const auto flush = [&](int u) {
    std::int32_t& k = (*beam_key)[column_beam[u]];
    k = std::min(k, ck[u]);
    ck[u] = kNothing;
  };
  ForEachBandPixel(
      frame, key_of, &column_beam, [ck](int u, std::int32_t k) { ck[u] = std::min(ck[u], k); },
      [&](int u, std::int32_t) { flush(u); });
  for (int u = 0; u < w; ++u) flush(u);
}

void DepthToScan::BandSurfaceMeans(const DepthFrame& frame, const PixelKey& key_of,
                                   const std::vector<std::int32_t>& beam_key,
                                   std::vector<float>* mean) const {
  // Per beam, the largest key of the window (keys are the bits of squared ranges, so their order
  // is the ranges'); -1 admits nothing. The extra last beam holds the columns outside the scan.
  std::vector<std::int32_t> last_key(beam_key.size(), -1);
  for (size_t b = 0; b < beam_key.size(); ++b) {
    if (beam_key[b] >= kTooClose) continue;
    const float r = std::sqrt(FromBits(beam_key[b]));
    const float far = r + static_cast<float>(options_.surface_window) * r * r;
    last_key[b] = std::min(Bits(far * far), kTooClose - 1);
  }
  // As BandKeys: each column sums its window's squared ranges while its beam stays, then flushes.
  const int w = intrinsics_.width;
  std::vector<double> sum(beam_key.size(), 0.0);
  std::vector<std::int64_t> count(beam_key.size(), 0);
  std::vector<std::int32_t> column_beam;
  std::vector<std::int32_t> column_last(w);
  for (int u = 0; u < w; ++u) column_last[u] = last_key[band_first_beam_[u]];
  std::vector<float> column_sum(w, 0.0f);
  std::vector<std::int32_t> column_count(w, 0);
  std::int32_t *cl = column_last.data(), *cc = column_count.data();
  float* cs = column_sum.data();
  const auto flush = [&](int u) {
    sum[column_beam[u]] += cs[u];
    count[column_beam[u]] += cc[u];
    cs[u] = 0.0f;
    cc[u] = 0;
  };
  ForEachBandPixel(
      frame, key_of, &column_beam,
      [cl, cs, cc](int u, std::int32_t k) {
        const int in = int{k <= cl[u]};
        cs[u] += in ? FromBits(k) : 0.0f;
        cc[u] += in;
      },
      [&](int u, std::int32_t beam) {
        flush(u);
        cl[u] = last_key[beam];
      });
  for (int u = 0; u < w; ++u) flush(u);
  // sqrt of the mean squared range: above the mean range by var / (2 r), 0.04 mm for the Xtion's
  // 17 mm at 3.5 m.
  mean->assign(beam_key.size() - 1, std::numeric_limits<float>::quiet_NaN());
  for (size_t b = 0; b + 1 < beam_key.size(); ++b) {
    if (count[b] > 0) (*mean)[b] = static_cast<float>(std::sqrt(sum[b] / count[b]));
  }
}

bool DepthToScan::Convert(const DepthFrame& frame, slam::LaserScan* scan,
                          std::string* error) const {
  const CameraIntrinsics& k = frame.intrinsics;
  if (k.width != intrinsics_.width || k.height != intrinsics_.height || k.fx != intrinsics_.fx ||
      k.fy != intrinsics_.fy || k.cx != intrinsics_.cx || k.cy != intrinsics_.cy) {
    *error = "depth frame " + std::to_string(k.width) + "x" + std::to_string(k.height) +
             " does not match the camera intrinsics the scan converter was built for (" +
             std::to_string(intrinsics_.width) + "x" + std::to_string(intrinsics_.height) + ")";
    return false;
  }
  if (frame.depth_m.size() != static_cast<size_t>(k.width) * k.height) {
    *error = "depth frame holds " + std::to_string(frame.depth_m.size()) + " values, expected " +
             std::to_string(static_cast<size_t>(k.width) * k.height);
    return false;
  }
  const int beams = options_.beams == 0 ? intrinsics_.width : options_.beams;
  std::vector<std::int32_t> beam_key(beams, kNothing);
  const PixelKey key_of{static_cast<float>(options_.range_min * options_.range_min),
                        static_cast<float>(options_.range_max * options_.range_max)};
  std::vector<float> surface;  // kBand with a surface window: the beams' surface means
  if (options_.mode == ScanMode::kRow) {
    RowKeys(frame, key_of, &beam_key);
  } else {
    BandKeys(frame, key_of, &beam_key);
    if (options_.surface_window > 0.0) BandSurfaceMeans(frame, key_of, beam_key, &surface);
  }

  scan->stamp_ns = frame.stamp_ns;
  scan->angle_min = geometry_.angle_min;
  scan->angle_increment = geometry_.angle_increment;
  scan->range_min = geometry_.range_min;
  scan->range_max = geometry_.range_max;
  scan->sensor_pose = geometry_.sensor_pose;
  scan->ranges.resize(beams);
  for (int i = 0; i < beams; ++i) {
    const bool mean = !surface.empty() && beam_key[i] < kTooClose;
    scan->ranges[i] = mean ? surface[i] : RangeOfKey(beam_key[i]);
  }
  return true;
}

}  // namespace testbed::hal
