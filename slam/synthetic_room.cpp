#include "slam/synthetic_room.hpp"

#include <cmath>
#include <limits>

#include "slam/map_update.hpp"
#include "slam/motion_model.hpp"
#include "slam/prepared_scan.hpp"
#include "slam/random.hpp"

namespace testbed::slam {

SyntheticRoom SyntheticRoom::Default() {
  std::vector<WallSegment> w = {
      {0, 0, 12, 0},       {12, 0, 12, 8},
      {12, 8, 0, 8},       {0, 8, 0, 0},  // outer walls
      {6, 0, 6, 3},                       // inner wall from the bottom
      {3, 5, 3.4, 5},      {3.4, 5, 3.4, 5.4},
      {3.4, 5.4, 3, 5.4},  {3, 5.4, 3, 5},  // pillar
      {9, 5.5, 10.5, 5.5}, {10.5, 5.5, 10.5, 6.2},
      {10.5, 6.2, 9, 6.2}, {9, 6.2, 9, 5.5},      // box
      {1, 1.5, 2, 1.0},                           // slanted panel
      {8, 1.5, 9.5, 1.5},  {9.5, 1.5, 9.5, 2.0},  // L-shaped shelf
  };
  return SyntheticRoom(std::move(w));
}

double SyntheticRoom::Cast(double x, double y, double a, double range_max) const {
  const double dx = std::cos(a), dy = std::sin(a);
  double best = std::numeric_limits<double>::infinity();
  for (const WallSegment& s : walls_) {
    const double ex = s.x1 - s.x0, ey = s.y1 - s.y0;
    const double denom = dx * ey - dy * ex;
    if (std::abs(denom) < 1e-12) continue;
    const double wx = s.x0 - x, wy = s.y0 - y;
    const double t = (wx * ey - wy * ex) / denom;  // along the ray
    const double u = (wx * dy - wy * dx) / denom;  // along the segment
    if (t > 0.0 && u >= 0.0 && u <= 1.0 && t < best) best = t;
  }
  return best <= range_max ? best : std::numeric_limits<double>::infinity();
}

LaserScan SyntheticRoom::Scan(const Pose2& base, int beams, double fov, double range_max,
                              std::int64_t stamp_ns) const {
  LaserScan scan;
  scan.stamp_ns = stamp_ns;
  scan.angle_min = -fov / 2;
  scan.angle_increment = beams > 1 ? fov / (beams - 1) : 0.0;
  scan.range_min = 0.05;
  scan.range_max = range_max;
  scan.ranges.resize(static_cast<std::size_t>(beams));
  for (int i = 0; i < beams; ++i) {
    const double a = base.theta + scan.angle_min + i * scan.angle_increment;
    scan.ranges[static_cast<std::size_t>(i)] =
        static_cast<float>(Cast(base.x, base.y, a, range_max));
  }
  return scan;
}

std::vector<Pose2> SyntheticLoop(int steps) {
  // A stadium-shaped loop: straight along y = 4 from x = 2 to 10, around a half circle of radius
  // 1.5 m, back along y = 7, and around again. About 0.1 m per step.
  std::vector<Pose2> poses;
  const double straight = 8.0, radius = 1.5;
  const double perimeter = 2 * straight + 2 * M_PI * radius;
  for (int k = 0; k <= steps; ++k) {
    double s = std::fmod(0.1 * k, perimeter);
    Pose2 p;
    if (s < straight) {
      p = {2.0 + s, 4.0, 0.0};
    } else if ((s -= straight) < M_PI * radius) {
      const double a = s / radius;
      p = {10.0 + radius * std::sin(a), 5.5 - radius * std::cos(a), NormalizeAngle(a)};
    } else if ((s -= M_PI * radius) < straight) {
      p = {10.0 - s, 7.0, NormalizeAngle(M_PI)};
    } else {
      s -= straight;
      const double a = s / radius;
      p = {2.0 - radius * std::sin(a), 5.5 + radius * std::cos(a), NormalizeAngle(M_PI + a)};
    }
    poses.push_back(p);
  }
  return poses;
}

SyntheticRun MakeSyntheticRun(int steps, std::uint64_t seed, int beams, double fov,
                              double range_max) {
  const SyntheticRoom room = SyntheticRoom::Default();
  SyntheticRun run;
  run.truth = SyntheticLoop(steps);
  RandomStream rng(seed);
  Pose2 odom = run.truth.front();
  for (std::size_t k = 0; k < run.truth.size(); ++k) {
    if (k > 0) {
      OdometryDelta d = DecomposeMotion(run.truth[k - 1], run.truth[k]);
      const double r1 = std::abs(d.rot1), r2 = std::abs(d.rot2), t = std::abs(d.trans);
      d.rot1 += (0.05 * r1 + 0.02 * t) * rng.Gaussian();
      d.trans += (0.05 * t + 0.01 * (r1 + r2)) * rng.Gaussian();
      d.rot2 += (0.05 * r2 + 0.02 * t) * rng.Gaussian();
      d.trans *= 1.01;
      d.rot1 *= 0.99;
      d.rot2 *= 0.99;
      odom = ApplyMotion(odom, d);
    }
    const std::int64_t stamp = static_cast<std::int64_t>(k) * 100000000;  // 10 Hz
    run.scans.push_back(room.Scan(run.truth[k], beams, fov, range_max, stamp));
    run.odometry.push_back({stamp, odom});
  }
  return run;
}

TiledGrid SyntheticRoomMap(const SyntheticRoom& room, const Pose2& truth, double resolution) {
  TiledGrid grid(resolution);
  const PrepareOptions prep;
  for (const Pose2& d : {Pose2{0, 0, 0}, Pose2{0.3, 0.1, 0.2}, Pose2{-0.2, -0.3, -0.3}}) {
    const Pose2 p{truth.x + d.x, truth.y + d.y, truth.theta + d.theta};
    IntegrateScan(grid, p, PrepareScan(room.Scan(p, 361, M_PI, 30.0, 0), prep), {0.85, -0.4, 5.0});
  }
  return grid;
}

SyntheticRoom PillarCorridor() {
  constexpr double kHalfWidth = 1.025, kDepth = 0.15, kWidth = 0.2;  // m
  std::vector<WallSegment> walls{{-2.0, -kHalfWidth, 40.0, -kHalfWidth},
                                 {-2.0, kHalfWidth, 40.0, kHalfWidth},
                                 {-2.0, -kHalfWidth, -2.0, kHalfWidth}};
  auto pillar = [&](double x, double side) {
    const double wall = side * kHalfWidth, face = side * (kHalfWidth - kDepth);
    walls.push_back({x, wall, x, face});
    walls.push_back({x, face, x + kWidth, face});
    walls.push_back({x + kWidth, face, x + kWidth, wall});
  };
  for (double x = 1.3; x < 40.0; x += 4.0) {
    pillar(x, 1.0);
    pillar(x + 1.48, -1.0);
  }
  return SyntheticRoom(walls);
}

}  // namespace testbed::slam
