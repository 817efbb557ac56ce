// EstimateNormals on hand-made point sequences (metres, base frame), radius 0.3 m: a straight
// wall, its ends, a corner, an occlusion gap and a pillar; and PrepareScan's open ends.
#include "slam/scan_normals.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace testbed::slam {
namespace {

constexpr double kRadius = 0.3;
constexpr double kAspect = 0.2;

// `n` points from (x0, y0) in steps of (dx, dy).
std::vector<MatchPoint> Line(double x0, double y0, double dx, double dy, int n) {
  std::vector<MatchPoint> p;
  for (int k = 0; k < n; ++k) p.push_back({x0 + k * dx, y0 + k * dy});
  return p;
}

bool HasNormal(const MatchPoint& p) { return p.nx != 0.0 || p.ny != 0.0; }

// A wall along y = 1, a point every 5 cm: the normal is (0, +-1) wherever two neighbours lie on
// each side; the two points at each closed end have none (the wall may stop there).
TEST(EstimateNormals, AStraightWallHasItsNormalBetweenItsEnds) {
  std::vector<MatchPoint> p = Line(0.0, 1.0, 0.05, 0.0, 21);
  EstimateNormals(kRadius, kAspect, {}, &p);
  for (std::size_t k = 0; k < p.size(); ++k) {
    SCOPED_TRACE(k);
    if (k < 2 || k + 2 >= p.size()) {
      EXPECT_FALSE(HasNormal(p[k]));
      continue;
    }
    EXPECT_NEAR(std::abs(p[k].ny), 1.0, 1e-9);
    EXPECT_NEAR(p[k].nx, 0.0, 1e-9);
  }
}

// Where the beam after the last return saw nothing within range, the wall runs on out of range:
// the last points get the wall's normal too (three neighbours on the other side suffice).
TEST(EstimateNormals, AnEndAtTheSensorsRangeIsOpen) {
  std::vector<MatchPoint> p = Line(0.0, 1.0, 0.05, 0.0, 21);
  std::vector<unsigned char> open(p.size(), kClosed);
  open.back() = kOpenAfter;
  EstimateNormals(kRadius, kAspect, open, &p);
  EXPECT_FALSE(HasNormal(p[0]));
  EXPECT_FALSE(HasNormal(p[1]));
  EXPECT_NEAR(std::abs(p[19].ny), 1.0, 1e-9);
  EXPECT_NEAR(std::abs(p[20].ny), 1.0, 1e-9);
}

// An L: along y = 1 to (1, 1), then down x = 1. Within the radius of the corner the stretch bends
// (its spread across a line is half its spread along): no normal; a radius away, each leg's own.
TEST(EstimateNormals, ACornerHasNoNormal) {
  std::vector<MatchPoint> p = Line(0.0, 1.0, 0.05, 0.0, 20);
  const std::vector<MatchPoint> down = Line(1.0, 1.0, 0.0, -0.05, 21);
  p.insert(p.end(), down.begin(), down.end());
  EstimateNormals(kRadius, kAspect, {}, &p);
  EXPECT_FALSE(HasNormal(p[20]));  // (1, 1)
  EXPECT_FALSE(HasNormal(p[19]));
  EXPECT_FALSE(HasNormal(p[21]));
  EXPECT_NEAR(std::abs(p[10].ny), 1.0, 1e-9);  // (0.5, 1): 0.5 m from the corner
  EXPECT_NEAR(std::abs(p[30].nx), 1.0, 1e-9);  // (1, 0.5)
}

// Two stretches of one wall 0.2 m apart (more than radius / 2: an occlusion edge, a door): the
// points next to the gap have one neighbour or none on that side, so none.
TEST(EstimateNormals, AGapIsAnEdge) {
  std::vector<MatchPoint> p = Line(0.0, 1.0, 0.05, 0.0, 10);  // to x = 0.45
  const std::vector<MatchPoint> after = Line(0.65, 1.0, 0.05, 0.0, 10);
  p.insert(p.end(), after.begin(), after.end());
  EstimateNormals(kRadius, kAspect, {}, &p);
  EXPECT_TRUE(HasNormal(p[7]));
  EXPECT_FALSE(HasNormal(p[8]));
  EXPECT_FALSE(HasNormal(p[9]));
  EXPECT_FALSE(HasNormal(p[10]));
  EXPECT_FALSE(HasNormal(p[11]));
  EXPECT_TRUE(HasNormal(p[12]));
}

// The near half of a pillar of radius 0.15 m seen from 2 m: across its chord the arc spreads
// about 0.3 of its spread along (above the aspect 0.2), so no return on it slides.
TEST(EstimateNormals, APillarHasNoNormal) {
  std::vector<MatchPoint> p;
  for (int k = 0; k <= 12; ++k) {
    const double a = M_PI / 2 + M_PI * k / 12.0;  // the half facing the sensor at the origin
    p.push_back({2.0 + 0.15 * std::cos(a), 0.15 * std::sin(a)});
  }
  EstimateNormals(kRadius, kAspect, {}, &p);
  for (const MatchPoint& q : p) EXPECT_FALSE(HasNormal(q));
}

// A fan onto the wall x = 2 with no return at either side: PrepareScan marks both end returns
// open, and every return gets the wall's normal.
TEST(EstimateNormals, PrepareScanOpensTheEndsWhereTheBeamBesideSawNothing) {
  LaserScan scan;
  scan.angle_min = -0.2;
  scan.angle_increment = 0.02;
  scan.range_min = 0.1;
  scan.range_max = 10.0;
  scan.ranges.push_back(std::numeric_limits<float>::infinity());
  for (int k = 1; k < 20; ++k) {
    scan.ranges.push_back(static_cast<float>(2.0 / std::cos(scan.angle_min + k * 0.02)));
  }
  scan.ranges.push_back(std::numeric_limits<float>::infinity());
  PrepareOptions o;
  o.match_beams = 0;
  o.normal_radius = kRadius;
  const PreparedScan prepared = PrepareScan(scan, o);
  ASSERT_EQ(prepared.match_points.size(), 19u);
  for (const MatchPoint& q : prepared.match_points) EXPECT_NEAR(std::abs(q.nx), 1.0, 1e-6);
  // Without normal_radius no normal is estimated.
  o.normal_radius = 0.0;
  for (const MatchPoint& q : PrepareScan(scan, o).match_points) EXPECT_FALSE(HasNormal(q));
}

}  // namespace
}  // namespace testbed::slam
