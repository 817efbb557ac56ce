#include "sim/render/row_band.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace testbed::sim {
namespace {

const hal::CameraIntrinsics kXtion{640, 480, 579.411, 579.411, 319.5, 239.5};

// Brute force: does any sampled point of row v (its vertical extent, depths over the range) fall in
// the height band?
bool RowSeesBand(const hal::CameraIntrinsics& k, const RowBandQuery& q, int v) {
  for (int i = 0; i <= 20; ++i) {
    const double b = (v - 0.5 + i / 20.0 - k.cy) / k.fy;
    for (int j = 0; j <= 200; ++j) {
      const double z = q.min_depth_m + (q.max_depth_m - q.min_depth_m) * j / 200.0;
      const double h =
          q.camera_height_m - z * (b * std::cos(q.camera_pitch_rad) + std::sin(q.camera_pitch_rad));
      if (h >= q.min_height_m && h <= q.max_height_m) return true;
    }
  }
  return false;
}

void ExpectMatchesBruteForce(const RowBandQuery& q) {
  const RowBand band = RowsSeeingHeightBand(kXtion, q);
  for (int v = 0; v < kXtion.height; ++v) {
    EXPECT_EQ(v >= band.row_begin && v < band.row_end, RowSeesBand(kXtion, q, v)) << "row " << v;
  }
}

TEST(RowBand, DefaultScanBandNeedsTheWholeImageOfALevelCamera) {
  // Heights 0.05..1.2 m from 0.8 m on: 0.4 m below and 0.75 m above the optical centre, which is
  // 290 and 543 px off-centre at 0.8 m, beyond the image's 240.
  const RowBand band = RowsSeeingHeightBand(kXtion, RowBandQuery{});
  EXPECT_EQ(band.row_begin, 0);
  EXPECT_EQ(band.row_end, 480);
}

TEST(RowBand, NarrowBandAroundTheCameraHeight) {
  RowBandQuery q;
  q.min_height_m = 0.3;
  q.max_height_m = 0.6;
  // |b| <= 0.15 / 0.8 at the nearest depth: 108.6 px around cy, rounded out to whole rows.
  const RowBand band = RowsSeeingHeightBand(kXtion, q);
  const double half = 0.15 / 0.8 * kXtion.fy;
  EXPECT_EQ(band.row_begin, static_cast<int>(std::ceil(kXtion.cy - half - 0.5)));
  EXPECT_EQ(band.row_end, static_cast<int>(std::floor(kXtion.cy + half + 0.5)) + 1);
  ExpectMatchesBruteForce(q);
}

TEST(RowBand, PitchedCameraAndFarBand) {
  RowBandQuery q;
  q.camera_pitch_rad = 10.0 * M_PI / 180.0;  // looking down
  q.min_height_m = 0.1;
  q.max_height_m = 0.3;
  q.max_depth_m = 5.0;
  ExpectMatchesBruteForce(q);
  q.min_height_m = 3.0;  // above anything a downward camera sees within 5 m at this height
  q.max_height_m = 4.0;
  const RowBand none = RowsSeeingHeightBand(kXtion, q);
  EXPECT_EQ(none.row_begin, none.row_end);
}

}  // namespace
}  // namespace testbed::sim
