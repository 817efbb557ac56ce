#include "sim/render/row_band.hpp"

#include <algorithm>
#include <cmath>

namespace testbed::sim {

RowBand RowsSeeingHeightBand(const hal::CameraIntrinsics& k, const RowBandQuery& q) {
  const double c = std::cos(q.camera_pitch_rad), s = std::sin(q.camera_pitch_rad);
  RowBand band{k.height, k.height};
  // A pixel covers rows v - 0.5 .. v + 0.5: test both edges so a row that the band only grazes
  // counts.
  auto sees = [&](double b) {
    const double slope = b * c + s;  // height drops by slope per metre of optical depth
    const double h_near = q.camera_height_m - q.min_depth_m * slope;
    const double h_far = q.camera_height_m - q.max_depth_m * slope;
    return std::max(h_near, h_far) >= q.min_height_m && std::min(h_near, h_far) <= q.max_height_m;
  };
  for (int v = 0; v < k.height; ++v) {
    const bool needed =
        sees((v - 0.5 - k.cy) / k.fy) || sees((v - k.cy) / k.fy) || sees((v + 0.5 - k.cy) / k.fy);
    if (needed) {
      if (band.row_begin == k.height) band.row_begin = v;
      band.row_end = v + 1;
    }
  }
  if (band.row_begin == k.height) band.row_end = k.height;
  return band;
}

}  // namespace testbed::sim
