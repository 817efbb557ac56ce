// A synthetic 2D world for tests and benchmarks (not part of the library): wall segments, an exact
// ray-casting laser, and a trajectory through the room. Scans are exact; tests add noise
// themselves.
#pragma once

#include <cstdint>
#include <vector>

#include "slam/pose2.hpp"
#include "slam/sensor_data.hpp"
#include "slam/tiled_grid.hpp"

namespace testbed::slam {

struct WallSegment {
  double x0, y0, x1, y1;  ///< metres, world frame
};

class SyntheticRoom {
 public:
  /// A 12 m x 8 m room with an inner wall, a pillar and a few boxes, so no pose is ambiguous.
  static SyntheticRoom Default();

  explicit SyntheticRoom(std::vector<WallSegment> walls) : walls_(std::move(walls)) {}

  /// Range along the ray from (x, y) at angle `a` to the nearest wall; +inf when none within
  /// `range_max`.
  double Cast(double x, double y, double a, double range_max) const;

  /// An exact scan from the sensor at `base` (sensor frame = base frame): `beams` beams spanning
  /// `fov` radians centred ahead, +inf where nothing is within range_max.
  LaserScan Scan(const Pose2& base, int beams, double fov, double range_max,
                 std::int64_t stamp_ns) const;

  const std::vector<WallSegment>& walls() const { return walls_; }

 private:
  std::vector<WallSegment> walls_;
};

/// A grid of `resolution` metres mapping `room` from exact scans (361 beams over 180 degrees, 30 m)
/// at `truth` and at two poses near it (0.3 m and 0.2 rad, 0.35 m and 0.3 rad off), each
/// integrated with log-odds +0.85 / -0.4, clamped at 5: a map to match scans from near `truth`.
TiledGrid SyntheticRoomMap(const SyntheticRoom& room, const Pose2& truth, double resolution);

/// A corridor 2.05 m wide and 42 m long from x = -2 (a wall closes that end), along +x, with a
/// pillar 0.2 m wide and 0.15 m deep on each side every 4 m (left at x = 1.3 + 4 n, right 1.48 m
/// further): what fixes the position along it for a narrow scan.
SyntheticRoom PillarCorridor();

/// A recorded run through SyntheticRoom::Default(): true poses, exact scans at them, and odometry
/// corrupted like the real-log benchmark (../shared/datasets/README.md): Gaussian noise on
/// (rot1, trans, rot2) with the four coefficients, then trans x 1.01 and rotations x 0.99.
struct SyntheticRun {
  std::vector<Pose2> truth;
  std::vector<LaserScan> scans;
  std::vector<OdometryReading> odometry;
};
SyntheticRun MakeSyntheticRun(int steps, std::uint64_t seed, int beams = 181, double fov = M_PI,
                              double range_max = 30.0);

/// `steps` + 1 poses along a rounded loop inside SyntheticRoom::Default() (about 0.1 m per step).
std::vector<Pose2> SyntheticLoop(int steps);

}  // namespace testbed::slam
