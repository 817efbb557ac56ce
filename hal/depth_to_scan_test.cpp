// Depth -> scan against beams computed by hand: a frontal wall on a 5x3 image, a wall at a known
// distance and angle, a table top above the optical row (seen in band mode only), a pitched camera,
// and invalid pixels (REP 117 classes, never a 0 m obstacle).
#include "hal/depth_to_scan.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <random>

namespace testbed::hal {
namespace {

constexpr double kDeg = M_PI / 180.0;

CameraIntrinsics Xtion() { return {640, 480, 570.3, 570.3, 319.5, 239.5}; }

// Fills a frame with depth(u, v).
DepthFrame MakeFrame(const CameraIntrinsics& k, const std::function<float(int, int)>& depth) {
  DepthFrame f;
  f.stamp_ns = 123456789;
  f.intrinsics = k;
  f.depth_m.resize(static_cast<size_t>(k.width) * k.height);
  for (int v = 0; v < k.height; ++v)
    for (int u = 0; u < k.width; ++u) f.depth_m[static_cast<size_t>(v) * k.width + u] = depth(u, v);
  return f;
}

// A tiny scene ray-cast by hand: floor z = 0, wall x = wall_x, and optionally a table-top slab
// x in [1.5, 2.3], y in [-0.5, 0.5], z in [0.72, 0.76]. The camera is at (0, 0, height) looking
// along +x, pitched down by `pitch`. Returns the optical depth (the ray's parameter per unit of
// optical z).
float RayCast(const CameraIntrinsics& k, int u, int v, double height, double pitch, double wall_x,
              bool table) {
  const double bx = 1.0, by = -(u - k.cx) / k.fx, bz = -(v - k.cy) / k.fy;  // body ray, x_body = 1
  const double cp = std::cos(pitch), sp = std::sin(pitch);
  const double d[3] = {cp * bx + sp * bz, by, -sp * bx + cp * bz};  // Ry(pitch) * b
  const double o[3] = {0.0, 0.0, height};
  double best = std::numeric_limits<double>::infinity();
  if (d[0] > 0) best = std::min(best, (wall_x - o[0]) / d[0]);
  if (d[2] < 0) best = std::min(best, -o[2] / d[2]);
  if (table) {
    const double lo[3] = {1.5, -0.5, 0.72}, hi[3] = {2.3, 0.5, 0.76};
    double t0 = 0.0, t1 = std::numeric_limits<double>::infinity();
    for (int i = 0; i < 3; ++i) {
      if (std::abs(d[i]) < 1e-12) {
        if (o[i] < lo[i] || o[i] > hi[i]) t0 = t1 + 1.0;
        continue;
      }
      double a = (lo[i] - o[i]) / d[i], b = (hi[i] - o[i]) / d[i];
      if (a > b) std::swap(a, b);
      t0 = std::max(t0, a);
      t1 = std::min(t1, b);
    }
    if (t0 <= t1) best = std::min(best, t0);
  }
  return static_cast<float>(best);
}

double BeamAngle(const slam::LaserScan& s, int i) { return s.angle_min + i * s.angle_increment; }

TEST(DepthToScan, RowModeFrontalWallOnATinyImage) {
  // Columns u = 0..4 look at x/z = -1, -0.5, 0, 0.5, 1: bearings 45, 26.57, 0, -26.57, -45 degrees.
  // Five beams from -45 to 45 degrees every 22.5: columns 4, 3, 2, 1, 0 round to beams 0..4.
  const CameraIntrinsics k{5, 3, 2.0, 2.0, 2.0, 1.0};
  DepthToScanOptions o;
  o.mode = ScanMode::kRow;
  o.range_min = 0.1;
  o.range_max = 10.0;
  DepthToScan conv(o, CameraMount{}, k);
  slam::LaserScan scan;
  std::string error;
  ASSERT_TRUE(conv.Convert(MakeFrame(k, [](int, int) { return 2.0f; }), &scan, &error)) << error;
  EXPECT_EQ(scan.stamp_ns, 123456789);
  ASSERT_EQ(scan.ranges.size(), 5u);
  EXPECT_NEAR(scan.angle_min, -45 * kDeg, 1e-12);
  EXPECT_NEAR(scan.angle_increment, 22.5 * kDeg, 1e-12);
  const double expected[5] = {2 * std::sqrt(2.0), 2 * std::sqrt(1.25), 2.0, 2 * std::sqrt(1.25),
                              2 * std::sqrt(2.0)};
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(scan.ranges[i], expected[i], 1e-6) << "beam " << i;
}

TEST(DepthToScan, RowModeUsesOnlyTheRowsAroundTheOpticalCentre) {
  const CameraIntrinsics k{5, 5, 2.0, 2.0, 2.0, 2.0};
  DepthToScanOptions o;
  o.mode = ScanMode::kRow;
  o.range_min = 0.1;
  o.scan_height = 3;  // rows cy - 1 .. cy + 1 = 1..3
  DepthToScan conv(o, CameraMount{}, k);
  slam::LaserScan scan;
  std::string error;
  // Row 0 holds a near obstacle that must not be seen; row 3 holds the minimum of the used rows.
  ASSERT_TRUE(
      conv.Convert(MakeFrame(k, [](int, int v) { return v == 0   ? 0.5f
                                                        : v == 3 ? 1.5f
                                                                 : 3.0f; }),
                   &scan, &error));
  EXPECT_NEAR(scan.ranges[2], 1.5, 1e-6);
}

// A vertical wall whose normal points at bearing phi, at distance d from the camera: the points
// with x cos(phi) + y sin(phi) = d. A column u at bearing b = atan((cx - u) / fx) sees it at planar
// range d / cos(b - phi) and optical depth d / (cos(phi) - sin(phi) (u - cx) / fx).
TEST(DepthToScan, WallAtKnownDistanceAndAngleInBothModes) {
  const CameraIntrinsics k = Xtion();
  const double d = 2.0, phi = 20 * kDeg;
  const auto wall = [&](int u, int) {
    return static_cast<float>(d / (std::cos(phi) - std::sin(phi) * (u - k.cx) / k.fx));
  };
  for (ScanMode mode : {ScanMode::kRow, ScanMode::kBand}) {
    for (int beams : {0, 320, 59}) {
      DepthToScanOptions o;
      o.mode = mode;
      o.beams = beams;
      o.range_min = 0.3;
      o.band_min_z = 0.05;
      o.band_max_z = 1.2;
      DepthToScan conv(o, CameraMount{}, k);
      slam::LaserScan scan;
      std::string error;
      ASSERT_TRUE(conv.Convert(MakeFrame(k, wall), &scan, &error)) << error;
      ASSERT_EQ(scan.ranges.size(), static_cast<size_t>(beams == 0 ? k.width : beams));
      int finite = 0;
      for (size_t i = 0; i < scan.ranges.size(); ++i) {
        if (std::isnan(scan.ranges[i])) continue;  // a beam no column falls into (beams = width)
        ++finite;
        // The bin's columns lie within half an increment of the beam's bearing b; the nearest of
        // them is within that slack of d / cos(b - phi): bound |d/db| * inc / 2 = d tan / cos * inc
        // / 2.
        const double b = BeamAngle(scan, static_cast<int>(i)) - phi;
        const double slack =
            d * std::abs(std::tan(b)) / std::cos(b) * scan.angle_increment / 2 * 1.001 + 1e-5;
        EXPECT_NEAR(scan.ranges[i], d / std::cos(b), slack) << "beam " << i << " of " << beams;
      }
      // At most one beam in 10 has no column (the central columns are 1/fx apart, the increment
      // 58.6 deg / 639 = 0.917 / fx), and none when beams < width.
      EXPECT_GE(finite, beams == 0 ? k.width * 9 / 10 : beams);
    }
  }
}

TEST(DepthToScan, TableTopAboveTheRowIsSeenInBandModeOnly) {
  const CameraIntrinsics k = Xtion();
  const double height = 0.45, wall_x = 3.0;
  const DepthFrame frame =
      MakeFrame(k, [&](int u, int v) { return RayCast(k, u, v, height, 0.0, wall_x, true); });
  CameraMount mount;
  mount.z = height;
  DepthToScanOptions o;
  o.beams = 59;
  o.range_min = 0.3;
  o.mode = ScanMode::kRow;
  slam::LaserScan row, band;
  std::string error;
  ASSERT_TRUE(DepthToScan(o, mount, k).Convert(frame, &row, &error)) << error;
  o.mode = ScanMode::kBand;
  ASSERT_TRUE(DepthToScan(o, mount, k).Convert(frame, &band, &error)) << error;

  int under_table = 0;
  for (int i = 0; i < o.beams; ++i) {
    const double b = BeamAngle(row, i);
    const double slack =
        std::abs(std::tan(b)) / std::cos(b) * row.angle_increment / 2 * 1.001 + 1e-5;
    // The optical row passes under the table (0.45 m < 0.72 m): it sees the wall.
    EXPECT_NEAR(row.ranges[i], wall_x / std::cos(b), wall_x * slack) << "row beam " << i;
    // Band mode sees the slab's front face x = 1.5 where its bearing is inside the slab's +-0.5 m.
    const double inner =
        std::atan(0.5 / 1.5) - row.angle_increment / 2;  // whole bin in front of slab
    if (std::abs(b) < inner) {
      ++under_table;
      EXPECT_NEAR(band.ranges[i], 1.5 / std::cos(b), 1.5 * slack) << "band beam " << i;
    } else if (std::abs(b) > std::atan(0.5 / 1.5) + row.angle_increment / 2) {
      EXPECT_NEAR(band.ranges[i], wall_x / std::cos(b), wall_x * slack) << "band beam " << i;
    }
  }
  EXPECT_GT(under_table, 20);  // atan(1/3) * 2 = 36.9 degrees of the 58.6
}

TEST(DepthToScan, PitchedCameraIgnoresTheFloorAndKeepsTheWallRange) {
  const CameraIntrinsics k = Xtion();
  const double height = 0.8, pitch = 15 * kDeg, wall_x = 2.5;
  const DepthFrame frame =
      MakeFrame(k, [&](int u, int v) { return RayCast(k, u, v, height, pitch, wall_x, false); });
  CameraMount mount;
  mount.z = height;
  mount.pitch = pitch;
  DepthToScanOptions o;
  o.beams = 59;
  o.range_min = 0.3;
  slam::LaserScan scan;
  std::string error;
  ASSERT_TRUE(DepthToScan(o, mount, k).Convert(frame, &scan, &error)) << error;
  for (int i = 0; i < o.beams; ++i) {
    const double b = BeamAngle(scan, i);
    const double slack =
        std::abs(std::tan(b)) / std::cos(b) * scan.angle_increment / 2 * 1.001 + 1e-5;
    // Floor points (z = 0, below the band) would be nearer than the wall; they must be dropped.
    EXPECT_NEAR(scan.ranges[i], wall_x / std::cos(b), wall_x * slack) << "beam " << i;
  }
}

TEST(DepthToScan, InvalidPixelsFollowRep117AndAreNeverZero) {
  const CameraIntrinsics k{5, 3, 2.0, 2.0, 2.0, 1.0};
  DepthToScanOptions o;
  o.range_min = 0.5;
  o.range_max = 4.0;
  o.band_min_z = -10.0;  // keep every height: this test is about range classes
  o.band_max_z = 10.0;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  for (ScanMode mode : {ScanMode::kRow, ScanMode::kBand}) {
    o.mode = mode;
    DepthToScan conv(o, CameraMount{}, k);
    slam::LaserScan scan;
    std::string error;
    // Beam b comes from column 4 - b. Column 4 (beam 0): no measurement (0, NaN, inf); column 3
    // (beam 1): beyond range_max; column 2 (beam 2): closer than range_min; column 1 (beam 3): one
    // valid pixel among too close ones; column 0 (beam 4): too close and too far.
    const float table[3][5] = {{6.0f, 0.2f, 0.1f, 6.0f, 0.0f},
                               {0.1f, 2.0f, 0.2f, 9.0f, nan},
                               {6.0f, 0.3f, 0.3f, 8.0f, inf}};
    ASSERT_TRUE(
        conv.Convert(MakeFrame(k, [&](int u, int v) { return table[v][u]; }), &scan, &error));
    ASSERT_EQ(scan.ranges.size(), 5u);
    EXPECT_TRUE(std::isnan(scan.ranges[0]));
    EXPECT_EQ(scan.ranges[1], inf);
    EXPECT_EQ(scan.ranges[2], -inf);
    EXPECT_NEAR(scan.ranges[3], 2.0 * std::sqrt(1.25), 1e-6);
    EXPECT_EQ(scan.ranges[4], -inf);
    for (float r : scan.ranges) EXPECT_NE(r, 0.0f);
  }
}

// DepthToScanOptions::surface_window on a 5 x 40 image (fx = 2; column u is beam 4 - u, and its
// planar range is its depth times c = hypot(1, (u - 2) / 2): 1 for column 2, sqrt(1.25) for columns
// 1 and 3). Column 2: a wall at 3 m whose rows read 3 -+ 1 or 3 cm; the nearest pixel is 2.97 m,
// the window reaches 2.97 + 0.010 * 2.97^2 = 3.058 m, so the beam is their root mean square,
// sqrt(9 + 0.0005) m. Column 1
// (beam 3): a chair leg at 2 m (2.236 m of range) in four rows before the wall (3.354 m): the
// window ends at 2.236 + 0.010 * 5 = 2.286 m, so the wall stays out and the beam is the leg.
// Column 3 (beam 1): depths 2.00 and 2.04 m (2.281 m of range), both within the window:
// sqrt((2^2 + 2.04^2) / 2) c.
// Window 0 keeps the nearest pixel.
TEST(DepthToScan, SurfaceWindowAveragesTheNearestSurface) {
  const CameraIntrinsics k{5, 40, 2.0, 2.0, 2.0, 19.5};
  const float wall[4] = {2.97f, 2.99f, 3.01f, 3.03f};
  const auto depth = [&](int u, int v) {
    if (u == 1 && v < 4) return 2.0f;
    if (u == 3) return v % 2 ? 2.04f : 2.0f;
    return wall[v % 4];
  };
  DepthToScanOptions o;
  o.mode = ScanMode::kBand;
  o.range_min = 0.5;
  o.range_max = 4.0;
  o.band_min_z = -100.0;  // every height: this test is about the range of a beam
  o.band_max_z = 100.0;
  slam::LaserScan scan;
  std::string error;
  o.surface_window = 0.010;
  ASSERT_TRUE(DepthToScan(o, CameraMount{}, k).Convert(MakeFrame(k, depth), &scan, &error));
  const double c = std::sqrt(1.25);
  EXPECT_NEAR(scan.ranges[2], std::sqrt(9.0005), 1e-5);
  EXPECT_NEAR(scan.ranges[3], 2.0 * c, 1e-5);
  EXPECT_NEAR(scan.ranges[1], std::sqrt((4.0 + 2.04 * 2.04) / 2.0) * c, 1e-5);
  o.surface_window = 0.0;
  ASSERT_TRUE(DepthToScan(o, CameraMount{}, k).Convert(MakeFrame(k, depth), &scan, &error));
  EXPECT_NEAR(scan.ranges[2], 2.97, 1e-6);
  EXPECT_NEAR(scan.ranges[1], 2.0 * c, 1e-5);
}

// Why the window: a wall at 3.5 m seen by three columns of 400 rows (fx = 1000: the three planar
// ranges are the depths to 2 micrometres), each pixel with the Xtion's axial noise, sigma = 1.4e-3
// * 3.5^2 = 17 mm. The nearest of 400 normal draws lies about 2.97 sigma (51 mm) short, and below
// 2 sigma short with probability 1 - 0.977^400, all but certainly. The surface mean is off by its
// standard error, sigma / 20 = 0.9 mm, plus the window's cut of the far tail (the window ends 7
// sigma past the nearest, 4 sigma past the wall: under 0.001 sigma; the
// root mean square adds sigma^2 / (2 z), 0.04 mm): within 4 standard errors, 3.5 mm.
TEST(DepthToScan, NearestPixelOfNoisyDepthIsShortAndTheSurfaceMeanIsNot) {
  const CameraIntrinsics k{3, 400, 1000.0, 1000.0, 1.0, 199.5};
  const double z = 3.5, sigma = 1.4e-3 * z * z;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, sigma);
  std::vector<float> drawn(static_cast<size_t>(k.width) * k.height);
  for (float& d : drawn) d = static_cast<float>(z + noise(rng));
  const DepthFrame frame = MakeFrame(k, [&](int u, int v) { return drawn[v * k.width + u]; });
  DepthToScanOptions o;
  o.mode = ScanMode::kBand;
  o.range_max = 5.0;
  o.band_min_z = -1000.0;  // every row (the band's height test is not what this is about)
  o.band_max_z = 1000.0;
  slam::LaserScan nearest, mean;
  std::string error;
  ASSERT_TRUE(DepthToScan(o, CameraMount{}, k).Convert(frame, &nearest, &error)) << error;
  o.surface_window = 0.010;
  ASSERT_TRUE(DepthToScan(o, CameraMount{}, k).Convert(frame, &mean, &error)) << error;
  ASSERT_EQ(mean.ranges.size(), 3u);
  for (int b = 0; b < 3; ++b) {
    EXPECT_LT(nearest.ranges[b], z - 2.0 * sigma) << "beam " << b;
    EXPECT_NEAR(mean.ranges[b], z, 4.0 * sigma / 20.0) << "beam " << b;
  }
}

TEST(DepthToScan, RejectsAFrameOfAnotherSize) {
  DepthToScanOptions o;
  DepthToScan conv(o, CameraMount{}, Xtion());
  const CameraIntrinsics small{320, 240, 285.0, 285.0, 159.5, 119.5};
  slam::LaserScan scan;
  std::string error;
  EXPECT_FALSE(conv.Convert(MakeFrame(small, [](int, int) { return 1.0f; }), &scan, &error));
  EXPECT_NE(error.find("320x240"), std::string::npos) << error;
}

TEST(DepthToScan, MountFromAnOpticalFrameRoundTrips) {
  // A level camera looking forward: optical z = base x, optical x = -base y, optical y = -base z.
  const double position[3] = {0.2, 0.0, 0.45};
  const double level[9] = {0, 0, 1, -1, 0, 0, 0, -1, 0};
  CameraMount m = CameraMountFromOpticalFrame(position, level);
  EXPECT_NEAR(m.roll, 0.0, 1e-12);
  EXPECT_NEAR(m.pitch, 0.0, 1e-12);
  EXPECT_NEAR(m.yaw, 0.0, 1e-12);
  EXPECT_EQ(m.z, 0.45);
  // Any mount -> its optical frame -> the same mount.
  const CameraMount tilted{0.1, 0.02, 0.5, 0.03, 0.2, -0.4};
  double body[9], optical[9];
  CameraMountRotation(tilted, body);
  for (int i = 0; i < 3;
       ++i) {  // optical columns: x_opt = -y_body, y_opt = -z_body, z_opt = x_body
    optical[3 * i + 0] = -body[3 * i + 1];
    optical[3 * i + 1] = -body[3 * i + 2];
    optical[3 * i + 2] = body[3 * i + 0];
  }
  const double p[3] = {tilted.x, tilted.y, tilted.z};
  m = CameraMountFromOpticalFrame(p, optical);
  EXPECT_NEAR(m.roll, tilted.roll, 1e-12);
  EXPECT_NEAR(m.pitch, tilted.pitch, 1e-12);
  EXPECT_NEAR(m.yaw, tilted.yaw, 1e-12);
  // Pitched down by 0.2 rad: the optical axis points forward and down.
  EXPECT_NEAR(optical[2 * 3 + 2], -std::sin(0.2), 1e-12);
}

TEST(DepthToScan, ValidatesOptions) {
  DepthToScanOptions o;
  EXPECT_EQ(ValidateDepthToScanOptions(o), "");
  o.beams = 1;
  EXPECT_NE(ValidateDepthToScanOptions(o), "");
  o = {};
  o.range_max = o.range_min;
  EXPECT_NE(ValidateDepthToScanOptions(o), "");
  o = {};
  o.band_min_z = 1.5;
  EXPECT_NE(ValidateDepthToScanOptions(o), "");
}

}  // namespace
}  // namespace testbed::hal
