// Which image rows can see a height band: the rows a virtual scan built from points at heights
// [min_height_m, max_height_m] (hal::DepthToScan's kBand) needs, so that only those are rendered
// (OffscreenRenderer::RenderDepthBand). Rows outside cannot contain such a point within the depth
// range.
#pragma once

#include "hal/sensor_data.hpp"

namespace testbed::sim {

struct RowBandQuery {
  double camera_height_m = 0.45;  ///< m: optical centre above the floor
  double camera_pitch_rad = 0.0;  ///< rad, > 0 looks down (ROS); roll must be 0
  double min_height_m = 0.05;     ///< m: lowest point height used
  double max_height_m = 1.2;      ///< m: highest point height used
  double min_depth_m = 0.8;  ///< m: nearest optical depth measured (DepthNoiseOptions::min_range_m)
  double max_depth_m = 3.5;  ///< m: farthest (DepthNoiseOptions::max_range_m)
};

struct RowBand {
  int row_begin = 0;  ///< first row needed
  int row_end = 0;    ///< one past the last; row_begin == row_end: no row sees the band
};

/// The rows [row_begin, row_end) of an image with intrinsics `k` that can see a point of the height
/// band within the depth range. A point at optical depth z on row v (b = (v - cy) / fy) is at
/// height h = camera_height - z (b cos(pitch) + sin(pitch)) whatever its column (pitch turns about
/// the optical x axis), linear in z: the row is needed when h over [min_depth, max_depth] meets the
/// band.
RowBand RowsSeeingHeightBand(const hal::CameraIntrinsics& k, const RowBandQuery& query);

}  // namespace testbed::sim
