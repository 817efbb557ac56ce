#include "slam/scan_matcher.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "slam/map_update.hpp"
#include "slam/prepared_scan.hpp"
#include "slam/synthetic_room.hpp"

namespace testbed::slam {
namespace {

constexpr double kResolution = 0.05;

TiledGrid RoomMap(const SyntheticRoom& room, const Pose2& truth) {
  return SyntheticRoomMap(room, truth, kResolution);
}

// An exact 181-beam scan of the synthetic room from `truth`, every return kept for matching.
PreparedScan ExactScan(const Pose2& truth) {
  PrepareOptions prep;
  prep.match_beams = 180;
  return PrepareScan(SyntheticRoom::Default().Scan(truth, 181, M_PI, 30.0, 0), prep);
}

// From a start 10 to 15 cm and 3 degrees off, hill climbing recovers the true pose. The score peaks
// where the end points are nearest the centres of the wall cells, which lie up to half a cell from
// the true walls: the bound is half a cell, and in heading half a cell over the ~2 m mean range.
TEST(ScanMatcher, RecoversAKnownOffsetInASyntheticRoom) {
  const Pose2 truth{4.0, 4.0, 0.3};
  const TiledGrid grid = RoomMap(SyntheticRoom::Default(), truth);
  const PreparedScan scan = ExactScan(truth);
  const ScanMatcher matcher{MatcherOptions{}};
  for (const Pose2& offset :
       {Pose2{0.12, -0.08, 0.05}, Pose2{-0.1, 0.1, -0.05}, Pose2{0.0, 0.15, 0.0}}) {
    const Pose2 start{truth.x + offset.x, truth.y + offset.y, truth.theta + offset.theta};
    const MatchResult m = matcher.Match(grid, start, scan.match_points);
    EXPECT_NEAR(m.pose.x, truth.x, kResolution / 2);
    EXPECT_NEAR(m.pose.y, truth.y, kResolution / 2);
    EXPECT_NEAR(m.pose.theta, truth.theta, kResolution / 2 / 2.0);
    EXPECT_GT(m.score, matcher.Score(grid, start, scan.match_points));
    // Almost every return lands next to a wall cell.
    EXPECT_GT(m.score, 0.8 * static_cast<double>(scan.match_points.size()));
  }
}

// With the coarse-to-fine stages on, the fine stage still places the scan to the same bounds, and
// the reported score is the fine kernel's score at the returned pose (what min_score is against).
TEST(ScanMatcher, CoarseToFineKeepsTheFinePrecisionAndScore) {
  const Pose2 truth{4.0, 4.0, 0.3};
  const TiledGrid grid = RoomMap(SyntheticRoom::Default(), truth);
  const PreparedScan scan = ExactScan(truth);
  MatcherOptions options;
  options.coarse_score_sigma = 0.1;
  options.coarse_levels = 2;
  const ScanMatcher matcher{options};
  for (const Pose2& offset :
       {Pose2{0.12, -0.08, 0.05}, Pose2{-0.1, 0.1, -0.05}, Pose2{0.0, 0.15, 0.0}}) {
    const Pose2 start{truth.x + offset.x, truth.y + offset.y, truth.theta + offset.theta};
    for (double sweep : {0.0, 0.2}) {
      const MatchResult m = matcher.Match(grid, start, scan.match_points, nullptr, sweep);
      EXPECT_NEAR(m.pose.x, truth.x, kResolution / 2);
      EXPECT_NEAR(m.pose.y, truth.y, kResolution / 2);
      EXPECT_NEAR(m.pose.theta, truth.theta, kResolution / 2 / 2.0);
      EXPECT_DOUBLE_EQ(m.score, matcher.Score(grid, m.pose, scan.match_points));
    }
  }
}

// The heading sweep finds a heading 0.5 rad off the odometry's, which the climb alone misses; a
// dominant sweep-only prior keeps the sweep at the odometry's heading, so the match is then the
// same as with no sweep at all.
TEST(ScanMatcher, SweepPriorWeightHoldsTheSweepAtTheOdometryHeading) {
  const Pose2 truth{4.0, 4.0, 0.3};
  const TiledGrid grid = RoomMap(SyntheticRoom::Default(), truth);
  const PreparedScan scan = ExactScan(truth);
  const Pose2 odometry{truth.x, truth.y, truth.theta + 0.5};
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity() * 1e-4;
  covariance(2, 2) = 0.05 * 0.05;
  // From the origin, so the prior's mean is `odometry`; 0.05 rad heading sigma.
  const MotionPrior prior(Pose2{}, odometry, covariance);
  MatcherOptions options;
  const MatchResult swept =
      ScanMatcher(options).Match(grid, odometry, scan.match_points, &prior, 0.4);
  EXPECT_NEAR(swept.pose.theta, truth.theta, 0.01);
  options.sweep_prior_weight = 1e6;
  const ScanMatcher held(options);
  const MatchResult kept = held.Match(grid, odometry, scan.match_points, &prior, 0.4);
  const MatchResult unswept = held.Match(grid, odometry, scan.match_points, &prior, 0.0);
  EXPECT_DOUBLE_EQ(kept.pose.theta, unswept.pose.theta);
  EXPECT_DOUBLE_EQ(kept.pose.x, unswept.pose.x);
  EXPECT_GT(std::abs(kept.pose.theta - truth.theta), 0.1);  // the climb alone does not get there
}

TEST(ScanMatcher, LikelihoodPeaksAtTheTruePose) {
  const SyntheticRoom room = SyntheticRoom::Default();
  const Pose2 truth{8.0, 3.5, -1.0};
  const TiledGrid grid = RoomMap(room, truth);
  const PreparedScan scan = PrepareScan(room.Scan(truth, 181, M_PI, 30.0, 0), PrepareOptions{});
  const ScanMatcher matcher{MatcherOptions{}};
  const double at_truth = matcher.LogLikelihood(grid, truth, scan.likelihood_points);
  EXPECT_GT(at_truth, matcher.LogLikelihood(grid, {8.05, 3.5, -1.0}, scan.likelihood_points));
  EXPECT_GT(at_truth, matcher.LogLikelihood(grid, {8.0, 3.45, -1.0}, scan.likelihood_points));
  EXPECT_GT(at_truth, matcher.LogLikelihood(grid, {8.0, 3.5, -0.97}, scan.likelihood_points));
}

// A wall two cells thick (cells 3 and 4 of row 0, one-metre cells) and a return at (4.5, 0.5),
// the middle of the back cell, on a beam along +x. Without the free-cell check it matches cell 4
// exactly (score ~1); with it, cell 4 is rejected (the cell before it along the beam, 3, is an
// obstacle) and the return matches cell 3's centre one cell away: score exp(-1 / 2).
TEST(ScanMatcher, FrontCheckRejectsACellBehindAnObstacleByHand) {
  TiledGrid grid(1.0);
  grid.AddReturn(3, 0, 0.85, 5.0);
  grid.AddReturn(4, 0, 0.85, 5.0);
  const std::vector<MatchPoint> points = {{4.5, 0.5, 1.0, 0.0}};
  MatcherOptions options;
  MapOptions map;
  map.resolution = 1.0;
  options.score_sigma = 1.0;
  EXPECT_GT(ScanMatcher(options, map).Score(grid, Pose2{}, points), 0.99);
  options.front_check = true;
  EXPECT_NEAR(ScanMatcher(options, map).Score(grid, Pose2{}, points), std::exp(-0.5), 0.005);
  // The same return on a beam along -x: cell 4 is then the wall's front face, and matches.
  const std::vector<MatchPoint> from_behind = {{4.5, 0.5, -1.0, 0.0}};
  EXPECT_GT(ScanMatcher(options, map).Score(grid, Pose2{}, from_behind), 0.99);
}

// What counts as an obstacle, one-metre cells. Cell (3, 3): one return (+0.85) and four beams
// through it (-0.4 each), log-odds -0.75. Cell (10, 3): four beams through it, never hit, -1.6.
TEST(ScanMatcher, AnObstacleWasHitAndIsAboveTheThresholdByHand) {
  TiledGrid grid(1.0);
  grid.AddReturn(3, 3, 0.85, 5.0);
  for (int k = 0; k < 4; ++k) {
    grid.AddLogOdds(3, 3, -0.4, 5.0);
    grid.AddLogOdds(10, 3, -0.4, 5.0);
  }
  EXPECT_FLOAT_EQ(NearestObstacleDistance2(grid, 3.5, 3.5, 0.0f), kNoMatch);  // -0.75 <= 0
  EXPECT_FLOAT_EQ(NearestObstacleDistance2(grid, 3.5, 3.5, -1.0f), 0.0f);     // -0.75 > -1
  // Above -2 but never hit: free space seen four times is not a wall.
  EXPECT_FLOAT_EQ(NearestObstacleDistance2(grid, 10.5, 3.5, -2.0f), kNoMatch);
}

TEST(ScanMatcher, NearestObstacleDistanceByHand) {
  TiledGrid grid(1.0);
  grid.AddReturn(3, 3, 0.85, 5.0);
  // (3.5, 3.5) is the obstacle cell's centre; (4.2, 3.5) is 0.7 cells from it; from (5.5, 3.5), in
  // cell (5, 3), the window spans cells 4..6 and misses cell 3.
  EXPECT_FLOAT_EQ(NearestObstacleDistance2(grid, 3.5, 3.5, 0.0f), 0.0f);
  EXPECT_NEAR(NearestObstacleDistance2(grid, 4.2, 3.5, 0.0f), 0.49f, 1e-5);
  EXPECT_FLOAT_EQ(NearestObstacleDistance2(grid, 5.5, 3.5, 0.0f), kNoMatch);
  // Across a tile border: the obstacle in the last cell of a tile, the point in the next tile.
  grid.AddReturn(kTileSize - 1, 0, 0.85, 5.0);
  EXPECT_NEAR(NearestObstacleDistance2(grid, kTileSize + 0.5, 0.5, 0.0f), 1.0f, 1e-5);
}

}  // namespace
}  // namespace testbed::slam

namespace testbed::slam {
namespace {

// A wall along x = 2 (0.05 m cells) from y = -0.62 to 0.62, mapped by one fan from the origin.
TiledGrid ShortWall() {
  LaserScan fan;
  fan.angle_min = -0.3;
  fan.angle_increment = 0.02;
  fan.range_min = 0.1;
  fan.range_max = 10.0;
  for (int k = 0; k <= 30; ++k) {
    fan.ranges.push_back(static_cast<float>(2.0 / std::cos(fan.angle_min + k * 0.02)));
  }
  TiledGrid grid(kResolution);
  IntegrateScan(grid, Pose2{}, PrepareScan(fan, PrepareOptions{}), {0.85, -0.4, 5.0});
  return grid;
}

// With along_weight 0 a return on the wall's line, 6 cm past its mapped end (the last hit, at
// y = 2 tan 0.3 = 0.62, lies in the 3 x 3 window of its cell), scores as one on the wall: its
// nearest hit lies along the wall, not across it. With the plain distance it scores
// exp(-d^2 / (2 sigma^2)) of that along-wall distance: 0.7 at d = 6 cm, sigma 7.5 cm. A return
// 4 cm behind the middle of the wall scores the same either way: its distance is all across.
TEST(ScanMatcher, AlongWeightZeroScoresAReturnByItsDistanceAcrossTheWall) {
  const TiledGrid grid = ShortWall();
  MatcherOptions across;
  across.along_weight = 0.0;
  const ScanMatcher plain{MatcherOptions{}}, sliding{across};
  const std::vector<MatchPoint> past_the_end = {{2.0, 0.68, 1.0, 0.0, -1.0, 0.0}};
  const std::vector<MatchPoint> behind = {{2.04, 0.0, 1.0, 0.0, -1.0, 0.0}};
  const double on_wall = plain.Score(grid, Pose2{}, {{2.0, 0.0, 1.0, 0.0, -1.0, 0.0}});
  EXPECT_GT(on_wall, 0.9);
  EXPECT_NEAR(sliding.Score(grid, Pose2{}, past_the_end), on_wall, 0.02);
  EXPECT_LT(plain.Score(grid, Pose2{}, past_the_end), on_wall - 0.2);
  EXPECT_NEAR(sliding.Score(grid, Pose2{}, behind), plain.Score(grid, Pose2{}, behind), 0.05);
  // A return with no normal keeps its full distance.
  const std::vector<MatchPoint> no_normal = {{2.0, 0.68, 1.0, 0.0}};
  EXPECT_DOUBLE_EQ(sliding.Score(grid, Pose2{}, no_normal), plain.Score(grid, Pose2{}, no_normal));
}

// The matcher's kernels (MatchKernel) give the same results to the bit: the log-likelihood and
// the score (the score's table hides a last-bit change, the log-likelihood does not) at 2,000
// random poses up to 2 m and 0.5 rad off, and the match (pose, score, evaluations) from a few
// starts whose climbs cross tile edges (32 cells, 1.6 m); with the plain distance, with normals
// (along_weight 0 and 0.5), for an even and an odd number of returns, with returns beyond the
// mapped tiles (a scan reaching 30 m in a 12 m room map: never-allocated tiles read as unknown).
// On a CPU without AVX2 both are the four-lane form and this holds trivially.
TEST(ScanMatcher, KernelsGiveTheSameResultsToTheBit) {
  const Pose2 truth{4.0, 4.0, 0.3};
  const TiledGrid grid = RoomMap(SyntheticRoom::Default(), truth);
  PrepareOptions prep;
  prep.normal_radius = 0.3;
  prep.match_beams = 180;
  const PreparedScan scan =
      PrepareScan(SyntheticRoom::Default().Scan(truth, 361, M_PI, 30.0, 0), prep);
  const std::vector<MatchPoint>& even = scan.match_points;
  std::vector<MatchPoint> odd = even;
  odd.pop_back();
  ASSERT_EQ(scan.match_points.size() % 2, 0u);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> metres(-2.0, 2.0), radians(-0.5, 0.5);
  for (double along : {1.0, 0.0, 0.5}) {
    MatcherOptions o;
    o.along_weight = along;
    o.coarse_score_sigma = 0.15;
    const ScanMatcher widest(o, MapOptions{}, LikelihoodOptions{}, MatchKernel::kWidest);
    const ScanMatcher four(o, MapOptions{}, LikelihoodOptions{}, MatchKernel::kFourLane);
    for (const std::vector<MatchPoint>* points :
         {&even, static_cast<const std::vector<MatchPoint>*>(&odd)}) {
      int differing = 0;
      for (int trial = 0; trial < 1000; ++trial) {
        const Pose2 x{truth.x + metres(rng), truth.y + metres(rng), truth.theta + radians(rng)};
        differing += widest.LogLikelihood(grid, x, *points) != four.LogLikelihood(grid, x, *points);
        differing += widest.Score(grid, x, *points) != four.Score(grid, x, *points);
      }
      EXPECT_EQ(differing, 0) << "along_weight " << along << ", " << points->size() << " returns";
      for (const Pose2& offset : {Pose2{0.12, -0.08, 0.05}, Pose2{-0.3, 0.2, -0.1},
                                  Pose2{0.0, 0.15, 0.0}, Pose2{1.7, -1.1, 0.4}}) {
        const Pose2 start{truth.x + offset.x, truth.y + offset.y, truth.theta + offset.theta};
        const MatchResult a = widest.Match(grid, start, *points, nullptr, 0.2);
        const MatchResult b = four.Match(grid, start, *points, nullptr, 0.2);
        EXPECT_EQ(a.pose.x, b.pose.x);
        EXPECT_EQ(a.pose.y, b.pose.y);
        EXPECT_EQ(a.pose.theta, b.pose.theta);
        EXPECT_EQ(a.score, b.score);
        EXPECT_EQ(a.evaluations, b.evaluations);
      }
    }
  }
}

}  // namespace
}  // namespace testbed::slam
