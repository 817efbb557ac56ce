// Depth image -> virtual planar laser scan (the paper's "low-cost laser scanner" from the Xtion).
//
// Two modes:
//  - kRow: compatible with ROS depthimage_to_laserscan. The minimum over `scan_height` rows around
//  the
//    optical centre; a column's bearing comes from the intrinsics (-atan2((u - cx) / fx, 1)); the
//    range is the planar distance hypot(x, z) of the pixel's 3D point in the optical frame (the
//    package ignores the row's y). Camera pitch and roll are ignored, as in that package.
//  - kBand: every valid pixel is projected to 3D in the base frame with the camera's mount (height,
//  pitch,
//    roll, yaw) and kept when its height above the floor lies in [band_min_z, band_max_z]; kept
//    points are binned by bearing around the camera's vertical axis and each bin keeps its nearest
//    planar range. Table tops and chair seats above the optical row are seen this way.
//
// Output follows REP 117 (slam/sensor_data.hpp): a finite range in [range_min, range_max] when a
// point was seen; -inf when the nearest candidate was closer than range_min; +inf when every
// candidate lay beyond range_max; NaN when the beam had no valid pixel at all (depth 0 = no
// measurement is "unknown", never a 0 m obstacle and never free space). Per beam, any finite
// in-range value beats -inf beats +inf beats NaN.
//
// Cost: the per-pixel ray geometry is precomputed at construction, so a conversion is one pass over
// the used pixels with no trigonometry (bench/depth_to_scan_bench.cpp).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "hal/sensor_data.hpp"
#include "slam/sensor_data.hpp"

namespace testbed::hal {

/// Pose of the depth camera on the base. Base frame: +x forward, +y left, +z up, origin on the
/// floor below the base's centre. The camera's body axes are x along the optical axis, y to the
/// image's left, z up (the optical frame of hal::CameraIntrinsics rotated: z_opt = x_body, x_opt =
/// -y_body, y_opt = -z_body); they are rotated from the base by yaw (about z), then pitch (about
/// y), then roll (about x), i.e. R = Rz(yaw) * Ry(pitch) * Rx(roll). Positive pitch looks down (ROS
/// convention).
struct CameraMount {
  double x = 0.0;      ///< m
  double y = 0.0;      ///< m
  double z = 0.45;     ///< m, height of the optical centre above the floor
  double roll = 0.0;   ///< rad
  double pitch = 0.0;  ///< rad, > 0 looks down
  double yaw = 0.0;    ///< rad, > 0 looks left
};

/// The mount of a camera whose optical frame (+z forward, +x right, +y down) sits at `position` (m,
/// base frame) with `rotation` (row-major 3x3 whose columns are the optical axes in the base
/// frame).
CameraMount CameraMountFromOpticalFrame(const double position[3], const double rotation[9]);

/// The rotation R = Rz(yaw) * Ry(pitch) * Rx(roll) of the camera body axes in the base frame
/// (row-major 3x3).
void CameraMountRotation(const CameraMount& mount, double rotation[9]);

enum class ScanMode { kRow, kBand };

struct DepthToScanOptions {
  ScanMode mode = ScanMode::kBand;  ///< see the file comment
  int beams = 0;  ///< number of beams over the field of view; 0 = one per image column (ROS)
  double range_min = 0.45;   ///< m (ROS default)
  double range_max = 10.0;   ///< m (ROS default)
  int scan_height = 1;       ///< kRow: rows around the optical centre (ROS default 1)
  double band_min_z = 0.05;  ///< m, kBand: lowest point height kept (above the floor)
  double band_max_z = 1.2;   ///< m, kBand: highest point height kept
  int band_row_step = 1;     ///< kBand: use every n-th image row (1 = every row)
  /// 1/m, kBand: a beam's range is the root mean square of its pixels' planar ranges that lie
  /// within surface_window * r^2 beyond its nearest pixel's range r: the samples of the nearest
  /// surface. A structured-light camera's depth noise grows as z^2, and the nearest of the
  /// hundred-odd noisy pixels a beam collects lies about 2.5 sigma short, so a nearest-pixel scan
  /// is shrunk more the farther it sees, and a scan matcher then finds the robot moved less than it
  /// did. For the Xtion (sigma_z = 1.4e-3 z^2, Khoshelham & Elberink 2012, and 1/8-pixel disparity
  /// steps of z^2 / 342 m), 0.010: the narrowest window whose estimate is as good as the whole
  /// surface's mean (docs/METHOD.md: bias under 0.2 mm and spread within 5 % of a wider window's
  /// at 1.5-3.5 m; 0.007 leaves 2.4 mm of spread at 3.5 m against 1.4 mm). A narrower window mixes
  /// less of a surface just behind the nearest. 0 = the nearest pixel (depthimage_to_laserscan's
  /// rule).
  double surface_window = 0.0;
};

/// Checks the options (positive ranges, range_min < range_max, band_min_z < band_max_z, beams >= 0,
/// scan_height >= 1, band_row_step >= 1). Returns an empty string when valid, else what is wrong.
std::string ValidateDepthToScanOptions(const DepthToScanOptions& options);

class DepthToScan {
 public:
  /// Precomputes the ray tables for images of `intrinsics`. The options must be valid
  /// (ValidateDepthToScanOptions) and the intrinsics positive; asserted.
  DepthToScan(const DepthToScanOptions& options, const CameraMount& mount,
              const CameraIntrinsics& intrinsics);

  /// Converts one frame; the scan's stamp is the frame's. Returns false with `*error` when the
  /// frame's size or intrinsics differ from the constructor's (the tables would be wrong).
  bool Convert(const DepthFrame& frame, slam::LaserScan* scan, std::string* error) const;

  /// The scan geometry every Convert produces (angles, range limits, sensor pose; empty ranges).
  const slam::LaserScan& ScanGeometry() const { return geometry_; }

 private:
  // The key of a pixel of depth z whose squared planar range would be r2: its range's float bits
  // (ordered as the ranges), or kTooClose / kTooFar / kNothing (depth_to_scan.cpp).
  struct PixelKey {
    float r2_min, r2_max;  // m^2
    std::int32_t operator()(float z, float r2, bool inside) const;
  };
  // Each beam's minimum key over the frame: one row (kRow) or the height band (kBand).
  void RowKeys(const DepthFrame& frame, const PixelKey& key_of,
               std::vector<std::int32_t>* beam_key) const;
  void BandKeys(const DepthFrame& frame, const PixelKey& key_of,
                std::vector<std::int32_t>* beam_key) const;
  // DepthToScanOptions::surface_window: per beam, the root mean square range of its pixels whose
  // keys lie within the window beyond its minimum key; NaN where it has no finite minimum.
  void BandSurfaceMeans(const DepthFrame& frame, const PixelKey& key_of,
                        const std::vector<std::int32_t>& beam_key, std::vector<float>* mean) const;
  // The band's pixels row by row: pixel(u, key) for every column u of each used row, with
  // (*column_beam)[u] the column's beam in that row; changed(u, new_beam) just before a column's
  // beam changes. *column_beam starts as band_first_beam_.
  template <typename Pixel, typename Changed>
  void ForEachBandPixel(const DepthFrame& frame, const PixelKey& key_of,
                        std::vector<std::int32_t>* column_beam, Pixel&& pixel,
                        Changed&& changed) const;
  DepthToScanOptions options_;
  CameraIntrinsics intrinsics_;
  slam::LaserScan geometry_;
  // kRow: per column, the beam index (-1: outside the scan) and hypot(x, z) / z.
  std::vector<std::int32_t> column_beam_;
  std::vector<float> column_range_per_depth_;
  int first_row_ = 0, last_row_ = 0;  // kRow: rows [first_row_, last_row_)
  // kBand: for each used row, the ray per metre of optical depth in the base frame is linear in the
  // column u: r(u) = r0 + u * du (du is the same for every row). A column's beam changes only
  // slowly from row to row (not at all for a level camera), so each column accumulates its minimum
  // key while its beam stays the same, and is flushed into the beam when it changes: the per-pixel
  // work is element-wise over a row and vectorises.
  struct BandRow {
    int v;
    float r0[3];
  };
  struct BeamChange {
    std::int32_t u;     // column
    std::int32_t beam;  // its beam from this row on (the extra beam `beams` = outside the scan)
  };
  std::vector<BandRow> band_rows_;
  std::vector<std::int32_t> band_first_beam_;  // per column, its beam in the first used row
  std::vector<std::size_t>
      band_row_changes_;  // changes of row i: [band_row_changes_[i], ...[i + 1])
  std::vector<BeamChange> band_changes_;
  float band_du_[3] = {0.0f, 0.0f, 0.0f};
  float camera_height_ = 0.0f;
};

/// Parses "row" / "band". Returns false for anything else.
bool ParseScanMode(const std::string& text, ScanMode* mode);
const char* ScanModeName(ScanMode mode);

}  // namespace testbed::hal
