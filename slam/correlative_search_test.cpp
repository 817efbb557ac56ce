#include "slam/correlative_search.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "slam/map_update.hpp"
#include "slam/scan_matcher.hpp"
#include "slam/synthetic_room.hpp"

namespace testbed::slam {
namespace {

constexpr double kResolution = 0.05;

// One obstacle cell at (10, 20): the field is 1 at its centre's cell and exp(-d^2 / (2 sigma^2))
// at the others, d the distance between cell centres; 0 beyond 3 sigma.
TEST(LikelihoodField, IsTheKernelOfTheNearestObstacle) {
  TiledGrid grid(kResolution);
  grid.AddReturn(10, 20, 0.85, 5.0);
  const double sigma = 0.1;
  const LikelihoodField f =
      BuildLikelihoodField(grid, QuantiseLogOdds(-2.5), 0.0, 0.0, 1.0, 1.5, sigma);
  auto at = [&](int cx, int cy) {
    return f.value[static_cast<std::size_t>(cy - f.min_cy) * f.width + (cx - f.min_cx)];
  };
  EXPECT_FLOAT_EQ(at(10, 20), 1.0f);
  const double d1 = kResolution, d2 = std::hypot(2 * kResolution, kResolution);
  EXPECT_NEAR(at(11, 20), std::exp(-d1 * d1 / (2 * sigma * sigma)), 1e-6);
  EXPECT_NEAR(at(8, 21), std::exp(-d2 * d2 / (2 * sigma * sigma)), 1e-6);
  EXPECT_EQ(at(18, 20), 0.0f);  // 8 cells = 0.4 m: beyond the kernel (3 sigma, rounded up)
}

// A coarse field (factor 2): the obstacle's map cell (10, 20) lies in field cell (5, 10).
TEST(LikelihoodField, CoarseCellsCoverFactorSquaredMapCells) {
  TiledGrid grid(kResolution);
  grid.AddReturn(11, 21, 0.85, 5.0);
  const LikelihoodField f =
      BuildLikelihoodField(grid, QuantiseLogOdds(-2.5), 0.0, 0.0, 1.0, 1.5, 0.2, 2);
  EXPECT_DOUBLE_EQ(f.resolution, 2 * kResolution);
  EXPECT_FLOAT_EQ(f.value[static_cast<std::size_t>(10 - f.min_cy) * f.width + (5 - f.min_cx)],
                  1.0f);
}

// Bands of rows built on a pool's threads give the field built in one piece, to the bit: scattered
// obstacles, negative cells among them, at field cells of one and of two map cells.
TEST(LikelihoodField, BuiltInBandsIsTheSame) {
  TiledGrid grid(kResolution);
  for (int k = 0; k < 60; ++k) grid.AddReturn((k * 37) % 71 - 30, (k * 53) % 67 - 25, 0.85, 5.0);
  ThreadPool pool(3);
  for (int factor : {1, 2}) {
    const LikelihoodField one =
        BuildLikelihoodField(grid, QuantiseLogOdds(-2.5), -1.2, -1.0, 2.1, 2.3, 0.1, factor);
    const LikelihoodField bands =
        BuildLikelihoodField(grid, QuantiseLogOdds(-2.5), -1.2, -1.0, 2.1, 2.3, 0.1, factor, &pool);
    ASSERT_EQ(one.width, bands.width);
    ASSERT_EQ(one.height, bands.height);
    EXPECT_EQ(one.value, bands.value) << "factor " << factor;
    EXPECT_GT(*std::max_element(one.value.begin(), one.value.end()), 0.9f);
  }
}

// A 10 x 10 field of 0.1 m cells whose value at cell (u, v) is u + 100 v, so that a pose's sum says
// which cells its points landed in. Heading 0, window +-0.2 m (offsets of -2..2 cells), no prior.
struct NumberedField {
  LikelihoodField field;
  NumberedField() {
    field.width = field.height = 10;
    field.resolution = 0.1;
    for (int v = 0; v < 10; ++v)
      for (int u = 0; u < 10; ++u) field.value.push_back(static_cast<float>(u + 100 * v));
  }
  CorrelativeResult Search(const Pose2& centre, const std::vector<MatchPoint>& points) const {
    CorrelativeWindow w;
    w.linear = 0.2;
    w.angular = 0.0;
    w.step_linear = 0.1;
    const MotionPrior no_prior(centre, Pose2{}, Eigen::Matrix3d::Identity());
    return CorrelativeSearch(field, points, centre, w, no_prior, 0.0);
  }
};

// Centre in cell (5, 5); points in cells (6, 5) and (5, 7): the sum at offset (dx, dy) is
// 1211 + 2 dx + 200 dy, largest at (+2, +2) (cells (8, 7) and (7, 9), still inside).
TEST(CorrelativeSearch, SumsTheCellsItsPointsLandIn) {
  const CorrelativeResult r = NumberedField().Search({0.55, 0.55, 0.0}, {{0.1, 0.0}, {0.0, 0.2}});
  EXPECT_EQ(r.evaluated, 25);
  EXPECT_DOUBLE_EQ(r.objective, 1615.0);
  EXPECT_NEAR(r.pose.x, 0.75, 1e-12);
  EXPECT_NEAR(r.pose.y, 0.75, 1e-12);
}

// Centre in cell (8, 5); points in cells (9, 5) and (7, 4). An offset that moves a point off the
// field drops it from the sum: with both in (dx <= 0) the sum is 916 + 2 dx + 200 dy, at most 1316
// at (0, +2); with dx > 0 only the second counts (at most 609). A point past the right edge must
// not be read as the next row's first cells (it would add 100 (v + 1) and win at dx = +1).
TEST(CorrelativeSearch, PointsOffTheFieldAddNothing) {
  const CorrelativeResult r = NumberedField().Search({0.85, 0.55, 0.0}, {{0.1, 0.0}, {-0.1, -0.1}});
  EXPECT_EQ(r.evaluated, 25);
  EXPECT_DOUBLE_EQ(r.objective, 1316.0);
  EXPECT_NEAR(r.pose.x, 0.85, 1e-12);
  EXPECT_NEAR(r.pose.y, 0.75, 1e-12);
}

// Windows of 3 x 3, 5 x 5 and 11 x 11 offsets, one and two field cells apart (rows of eight poses
// summed at once, of four, and the one or three left side by side), over 40 fields of
// pseudo-random values: the best objective is the largest of the sums a plain loop makes, float
// by float in point order, and the first such pose in row order. The best lies among the poses
// summed side by side in some of the cases of each window (checked), so those sums are compared
// too.
TEST(CorrelativeSearch, WideRowsSumAsOnePoseAtATime) {
  std::vector<MatchPoint> points;
  for (int k = 0; k < 23; ++k) points.push_back({0.1 * (k % 7) - 0.3, 0.1 * (k % 5) - 0.2});
  const Pose2 centre{2.05, 2.05, 0.0};
  const MotionPrior no_prior(centre, Pose2{}, Eigen::Matrix3d::Identity());
  for (int step : {1, 2}) {
    for (int n : {1, 2, 5}) {
      const int side = 2 * n + 1;
      // The first column summed side by side: after the rows of eight (step 1 only) and of four.
      int first_left = step == 1 ? side / 8 * 8 : 0;
      first_left += (side - first_left) / 4 * 4;
      int best_left = 0;
      for (unsigned field_seed = 1; field_seed <= 40; ++field_seed) {
        LikelihoodField field;
        field.width = field.height = 40;
        field.resolution = 0.1;
        unsigned state = field_seed;
        for (int k = 0; k < 1600; ++k) {
          state = state * 1103515245u + 12345u;
          field.value.push_back(static_cast<float>((state >> 16) % 997) / 997.0f);
        }
        CorrelativeWindow w;
        w.linear = 0.1 * n * step;
        w.angular = 0.0;
        w.step_linear = 0.1 * step;
        const CorrelativeResult r = CorrelativeSearch(field, points, centre, w, no_prior, 0.0);
        float best = -1.0f;
        int best_dx = 0, best_dy = 0;
        for (int dy = -n; dy <= n; ++dy) {
          for (int dx = -n; dx <= n; ++dx) {
            float sum = 0.0f;
            for (const MatchPoint& p : points) {
              const int u = static_cast<int>(std::floor((centre.x + p.x) / 0.1)) + dx * step;
              const int v = static_cast<int>(std::floor((centre.y + p.y) / 0.1)) + dy * step;
              sum += field.value[static_cast<std::size_t>(v) * 40 + u];
            }
            if (sum > best) {
              best = sum;
              best_dx = dx;
              best_dy = dy;
            }
          }
        }
        EXPECT_EQ(r.evaluated, side * side);
        EXPECT_EQ(r.objective, static_cast<double>(best)) << "step " << step << ", n " << n;
        EXPECT_NEAR(r.pose.x, centre.x + 0.1 * step * best_dx, 1e-12);
        EXPECT_NEAR(r.pose.y, centre.y + 0.1 * step * best_dy, 1e-12);
        best_left += best_dx + n >= first_left;
      }
      EXPECT_GT(best_left, 0) << "step " << step << ", n " << n;
    }
  }
}

// The map of the synthetic room seen from `truth`; its scan from there.
struct RoomCase {
  TiledGrid grid{kResolution};
  PreparedScan scan;
};
RoomCase MakeRoomCase(const Pose2& truth) {
  RoomCase c;
  PrepareOptions prep;
  prep.match_beams = 180;
  const SyntheticRoom room = SyntheticRoom::Default();
  IntegrateScan(c.grid, truth, PrepareScan(room.Scan(truth, 361, M_PI, 30.0, 0), prep),
                {0.85, -0.4, 5.0});
  c.scan = PrepareScan(room.Scan(truth, 181, M_PI, 30.0, 0), prep);
  return c;
}

// Odometry 0.5 m and 0.35 rad off (several times the hill climb's reach): with a window sized for
// that error, the search lands within a fine step of the truth: one cell in x and y, and in heading
// the fine lattice step (half a kernel over the farthest return searched, <= 10 m) plus the half
// cell the cell centres are off the walls over the ~2 m mean range.
TEST(SearchMotionCorrection, RecoversAnOffsetBeyondTheClimbsReach) {
  const Pose2 previous{3.0, 4.0, 0.0};
  const Pose2 truth{4.0, 4.0, 0.3};
  const RoomCase c = MakeRoomCase(truth);
  // Odometry that says the robot went to (4.5, 3.8, -0.05): a wide prior around that.
  const Pose2 odometry_end{4.5, 3.8, -0.05};
  const Pose2 relative = Between(previous, odometry_end);
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  cov.diagonal() << 0.2 * 0.2, 0.2 * 0.2, 0.15 * 0.15;  // 3 sigma: 0.6 m, 0.45 rad
  const MotionPrior prior(previous, relative, cov);
  SearchOptions options;
  const Pose2 correction = SearchMotionCorrection(c.grid, QuantiseLogOdds(-2.5), prior, cov,
                                                  c.scan.match_points, options)
                               .correction;
  const Pose2 found = Compose(previous, correction);
  EXPECT_NEAR(found.x, truth.x, kResolution);
  EXPECT_NEAR(found.y, truth.y, kResolution);
  EXPECT_NEAR(found.theta, truth.theta, 0.5 * options.kernel_sigma / 10.0 + 0.5 * kResolution / 2);
  // The plain climb from the odometry stays in a wrong basin: the search is what recovers it.
  const ScanMatcher matcher{MatcherOptions{}};
  const MatchResult climb = matcher.Match(c.grid, odometry_end, c.scan.match_points);
  EXPECT_GT(std::hypot(climb.pose.x - truth.x, climb.pose.y - truth.y), 0.2);
}

// With a window too small to reach the truth, the search returns a pose inside its window: it never
// jumps further than the motion model allows.
TEST(SearchMotionCorrection, StaysInsideItsWindow) {
  const Pose2 previous{3.0, 4.0, 0.0};
  const Pose2 truth{4.0, 4.0, 0.3};
  const RoomCase c = MakeRoomCase(truth);
  const Pose2 odometry_end{4.5, 3.8, -0.05};
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  cov.diagonal() << 0.01 * 0.01, 0.01 * 0.01, 0.01 * 0.01;
  const MotionPrior prior(previous, Between(previous, odometry_end), cov);
  SearchOptions options;  // window clamped to its minimum: 0.1 m, 0.1 rad (plus one coarse step)
  const Pose2 found = Compose(previous, SearchMotionCorrection(c.grid, QuantiseLogOdds(-2.5), prior,
                                                               cov, c.scan.match_points, options)
                                            .correction);
  EXPECT_LE(std::abs(found.x - odometry_end.x), options.min_linear + 2 * kResolution + 1e-9);
  EXPECT_LE(std::abs(found.y - odometry_end.y), options.min_linear + 2 * kResolution + 1e-9);
  EXPECT_LE(std::abs(NormalizeAngle(found.theta - odometry_end.theta)), options.min_angular + 0.05);
}

// A filter that lost its heading: odometry 1.6 rad off, more than the window (clamped to 1 rad)
// reaches. The normal search's best pose explains little of the scan; the whole-circle search
// finds the truth (within the tolerances above) and explains most of it.
TEST(SearchMotionCorrection, TheWholeCircleFindsALostHeading) {
  const Pose2 previous{3.0, 4.0, 0.0};
  const Pose2 truth{4.0, 4.0, 0.3};
  const RoomCase c = MakeRoomCase(truth);
  const Pose2 odometry_end{4.1, 3.9, 0.3 + 1.6};
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  cov.diagonal() << 0.1 * 0.1, 0.1 * 0.1, 0.8 * 0.8;
  const MotionPrior prior(previous, Between(previous, odometry_end), cov);
  SearchOptions options;
  const SearchResult normal = SearchMotionCorrection(c.grid, QuantiseLogOdds(-2.5), prior, cov,
                                                     c.scan.match_points, options);
  const SearchResult wide = SearchMotionCorrection(c.grid, QuantiseLogOdds(-2.5), prior, cov,
                                                   c.scan.match_points, options, true);
  const Pose2 lost = Compose(previous, normal.correction);
  EXPECT_GT(std::abs(NormalizeAngle(lost.theta - truth.theta)), 0.5);
  const Pose2 found = Compose(previous, wide.correction);
  EXPECT_NEAR(found.x, truth.x, kResolution);
  EXPECT_NEAR(found.y, truth.y, kResolution);
  EXPECT_NEAR(found.theta, truth.theta, 0.5 * options.kernel_sigma / 10.0 + 0.5 * kResolution / 2);
  // At the truth most returns lie within a cell of a wall: the fine kernel there is >= exp(-1/8).
  EXPECT_GT(wide.score_fraction, 0.8);
  EXPECT_LT(normal.score_fraction, 0.5 * wide.score_fraction);
  EXPECT_GT(wide.evaluated, normal.evaluated);
}

// The heading runs searched on a pool's threads and merged in order give the result of one
// thread, to the bit, for the normal and the whole-circle search (a window where many poses score
// alike: the first of them must win whichever thread found it).
TEST(SearchMotionCorrection, APoolGivesTheSameResult) {
  const Pose2 previous{3.0, 4.0, 0.0};
  const RoomCase c = MakeRoomCase({4.0, 4.0, 0.3});
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  cov.diagonal() << 0.1 * 0.1, 0.1 * 0.1, 0.8 * 0.8;
  const MotionPrior prior(previous, Between(previous, {4.1, 3.9, 1.9}), cov);
  for (const bool whole_circle : {false, true}) {
    const SearchResult one = SearchMotionCorrection(c.grid, QuantiseLogOdds(-2.5), prior, cov,
                                                    c.scan.match_points, {}, whole_circle);
    for (int threads : {2, 3}) {
      ThreadPool pool(threads);
      const SearchResult many = SearchMotionCorrection(
          c.grid, QuantiseLogOdds(-2.5), prior, cov, c.scan.match_points, {}, whole_circle, &pool);
      EXPECT_EQ(many.correction.x, one.correction.x);
      EXPECT_EQ(many.correction.y, one.correction.y);
      EXPECT_EQ(many.correction.theta, one.correction.theta);
      EXPECT_EQ(many.score_fraction, one.score_fraction);
      EXPECT_EQ(many.evaluated, one.evaluated);
    }
  }
}

}  // namespace
}  // namespace testbed::slam
