#include "slam/map_accuracy.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace testbed::slam {
namespace {

// width x height cells of `fill`; 1 m cells from (0, 0) unless told, so cell (c, r) spans
// [c, c + 1) x [r, r + 1) and hand-placed walls are easy to follow.
ProbabilityGrid Grid(int width, int height, float fill, double resolution = 1.0,
                     double origin_x = 0.0) {
  ProbabilityGrid g;
  g.resolution = resolution;
  g.origin_x = origin_x;
  g.origin_y = 0.0;
  g.width = width;
  g.height = height;
  g.probability.assign(static_cast<std::size_t>(width) * height, fill);
  return g;
}

void Set(ProbabilityGrid* g, int col, int row, float p) {
  g->probability[static_cast<std::size_t>(row) * g->width + col] = p;
}

// Rows row0..row1 (inclusive) of column `col`.
void Column(ProbabilityGrid* g, int col, int row0, int row1, float p) {
  for (int r = row0; r <= row1; ++r) Set(g, col, r, p);
}

MapAccuracy Evaluate(const ProbabilityGrid& estimate, const ProbabilityGrid& truth,
                     const Pose2& estimate_to_truth, std::vector<int> tolerances = {0, 1, 2}) {
  MapAccuracyOptions options;
  options.tolerances_cells = std::move(tolerances);
  MapAccuracy a;
  std::string error;
  EXPECT_TRUE(EvaluateMapAccuracy(estimate, truth, estimate_to_truth, options, &a, &error))
      << error;
  EXPECT_EQ(a.within.size(), options.tolerances_cells.size());
  return a;
}

// 6 x 6 free room with a wall along column `col`.
ProbabilityGrid WallAt(int col) {
  ProbabilityGrid g = Grid(6, 6, 0.0f);
  Column(&g, col, 0, 5, 1.0f);
  return g;
}

TEST(MapAccuracy, IdenticalMapsMatchPerfectly) {
  const ProbabilityGrid truth = WallAt(3);
  const MapAccuracy a = Evaluate(truth, truth, Pose2{});
  EXPECT_EQ(a.estimated_occupied, 6);
  EXPECT_EQ(a.estimated_free, 30);
  EXPECT_EQ(a.estimated_free_compared, 30);
  EXPECT_EQ(a.free_on_truth_free, 30);
  EXPECT_DOUBLE_EQ(a.free_agreement, 1.0);
  EXPECT_EQ(a.truth_occupied, 6);
  for (const ToleranceAccuracy& t : a.within) {
    EXPECT_EQ(t.matched_occupied, 6) << "k = " << t.tolerance_cells;
    EXPECT_DOUBLE_EQ(t.precision, 1.0);
    EXPECT_EQ(t.truth_observed, 6);
    EXPECT_EQ(t.truth_recalled, 6);
    EXPECT_DOUBLE_EQ(t.recall, 1.0);
    EXPECT_TRUE(t.precision_valid && t.recall_valid);
  }
}

TEST(MapAccuracy, OneCellOffMatchesWithinOneButNotZero) {
  // Estimated wall in column 3, true wall in column 4: 1 cell apart.
  const MapAccuracy a = Evaluate(WallAt(3), WallAt(4), Pose2{});
  EXPECT_EQ(a.within[0].matched_occupied, 0);
  EXPECT_DOUBLE_EQ(a.within[0].precision, 0.0);
  EXPECT_TRUE(a.within[0].precision_valid);
  // Every truth cell holds a known estimate centre, so all 6 wall cells are observed.
  EXPECT_EQ(a.within[0].truth_observed, 6);
  EXPECT_EQ(a.within[0].truth_recalled, 0);
  EXPECT_DOUBLE_EQ(a.within[1].precision, 1.0);
  EXPECT_DOUBLE_EQ(a.within[1].recall, 1.0);
  // The 6 estimated free cells of column 4 lie on the true wall: 24 / 30.
  EXPECT_EQ(a.estimated_free_compared, 30);
  EXPECT_EQ(a.free_on_truth_free, 24);
  EXPECT_DOUBLE_EQ(a.free_agreement, 0.8);
}

TEST(MapAccuracy, ListsTheOccupiedCellsPrecisionCountsAgainst) {
  // True wall in column 0. Estimated: the wall (column 0), a phantom cell at (2, 4), 2 cells off,
  // and one at (5, 1), 5 cells off; a cell estimated occupied beyond the truth grid's right edge
  // (the estimate is wider) is never matched.
  ProbabilityGrid estimate = Grid(7, 6, 0.0f);
  Column(&estimate, 0, 0, 5, 1.0f);
  Set(&estimate, 2, 4, 1.0f);
  Set(&estimate, 5, 1, 1.0f);
  Set(&estimate, 6, 3, 1.0f);  // x = 6.5: outside the 6-wide truth
  const MapAccuracy a = Evaluate(estimate, WallAt(0), Pose2{}, {0, 1, 2});
  const auto index = [](int col, int row) { return static_cast<std::int64_t>(row) * 7 + col; };
  EXPECT_EQ(a.within[0].unmatched_cells,
            (std::vector<std::int64_t>{index(5, 1), index(6, 3), index(2, 4)}));
  EXPECT_EQ(a.within[1].unmatched_cells, a.within[0].unmatched_cells);
  EXPECT_EQ(a.within[2].unmatched_cells, (std::vector<std::int64_t>{index(5, 1), index(6, 3)}));
  EXPECT_EQ(a.within[2].matched_occupied + 2, a.estimated_occupied);
}

TEST(MapAccuracy, AlignmentShiftIsApplied) {
  // x + 1 m moves the estimated wall of column 3 onto the true one of column 4 exactly; the
  // estimate's column 5 lands at x = 6.5, outside the truth: its 6 free cells are not compared.
  const MapAccuracy a = Evaluate(WallAt(3), WallAt(4), Pose2{1.0, 0.0, 0.0});
  EXPECT_DOUBLE_EQ(a.within[0].precision, 1.0);
  EXPECT_DOUBLE_EQ(a.within[0].recall, 1.0);
  EXPECT_EQ(a.estimated_occupied_outside, 0);
  EXPECT_EQ(a.estimated_free, 30);
  EXPECT_EQ(a.estimated_free_compared, 24);
  EXPECT_DOUBLE_EQ(a.free_agreement, 1.0);
}

TEST(MapAccuracy, TwoCellsOffFailsWithinOnePassesWithinTwo) {
  const MapAccuracy a =
      Evaluate(WallAt(3), WallAt(5), Pose2{}, MapAccuracyOptions{}.tolerances_cells);
  ASSERT_EQ(a.within.size(), 2u);
  EXPECT_EQ(a.within[0].tolerance_cells, 1);
  EXPECT_EQ(a.within[1].tolerance_cells, 2);
  EXPECT_DOUBLE_EQ(a.within[0].precision, 0.0);
  EXPECT_DOUBLE_EQ(a.within[0].recall, 0.0);
  EXPECT_DOUBLE_EQ(a.within[1].precision, 1.0);
  EXPECT_DOUBLE_EQ(a.within[1].recall, 1.0);
}

using Cells = std::vector<std::pair<int, int>>;  // (column, row)

TEST(MapAccuracy, QuarterTurnOfARotatedEstimateMatches) {
  // T = (6, 0, +90 deg) maps (x, y) to (6 - y, x): the centre of estimate cell (c, r) lands in
  // truth cell (5 - r, c). The true L-shaped wall (1,1) (2,1) (3,1) (1,2) (1,3) is therefore seen
  // by the estimate at (1,4) (1,3) (1,2) (2,4) (3,4).
  ProbabilityGrid truth = Grid(6, 6, 0.0f);
  for (const auto& [c, r] : Cells{{1, 1}, {2, 1}, {3, 1}, {1, 2}, {1, 3}}) {
    Set(&truth, c, r, 1.0f);
  }
  ProbabilityGrid estimate = Grid(6, 6, 0.0f);
  for (const auto& [c, r] : Cells{{1, 4}, {1, 3}, {1, 2}, {2, 4}, {3, 4}}) {
    Set(&estimate, c, r, 1.0f);
  }
  const MapAccuracy a = Evaluate(estimate, truth, Pose2{6.0, 0.0, M_PI / 2});
  EXPECT_DOUBLE_EQ(a.within[0].precision, 1.0);
  EXPECT_DOUBLE_EQ(a.within[0].recall, 1.0);
  EXPECT_EQ(a.estimated_free_compared, 31);
  EXPECT_DOUBLE_EQ(a.free_agreement, 1.0);
  // Without the rotation only (1,2) and (1,3) coincide: 2 / 5.
  const MapAccuracy unrotated = Evaluate(estimate, truth, Pose2{});
  EXPECT_DOUBLE_EQ(unrotated.within[0].precision, 0.4);
}

TEST(MapAccuracy, PhantomWallLowersPrecision) {
  // The true wall (6 cells of column 3) plus a phantom in column 0, rows 0-3 (4 cells), 3 cells
  // from the wall: 6 of 10 occupied cells match within 1 and within 2.
  ProbabilityGrid estimate = WallAt(3);
  Column(&estimate, 0, 0, 3, 0.9f);
  const MapAccuracy a = Evaluate(estimate, WallAt(3), Pose2{});
  EXPECT_EQ(a.estimated_occupied, 10);
  for (int k = 1; k <= 2; ++k) {
    EXPECT_EQ(a.within[k].matched_occupied, 6);
    EXPECT_DOUBLE_EQ(a.within[k].precision, 0.6);
    EXPECT_DOUBLE_EQ(a.within[k].recall, 1.0);
  }
  EXPECT_EQ(a.estimated_free, 26);
  EXPECT_DOUBLE_EQ(a.free_agreement, 1.0);
}

TEST(MapAccuracy, UnseenTrueWallsDoNotLowerRecall) {
  // True walls in columns 2 and 5; the estimate knows columns 0-2 only. Column 5 is 3 cells from
  // anything known, so it is not observed within 1 or 2 (counting it would give 6 / 12).
  ProbabilityGrid truth = WallAt(2);
  Column(&truth, 5, 0, 5, 1.0f);
  ProbabilityGrid estimate = Grid(6, 6, -1.0f);
  Column(&estimate, 0, 0, 5, 0.1f);
  Column(&estimate, 1, 0, 5, 0.1f);
  Column(&estimate, 2, 0, 5, 0.9f);
  const MapAccuracy a = Evaluate(estimate, truth, Pose2{}, {1, 2});
  EXPECT_EQ(a.truth_occupied, 12);
  for (const ToleranceAccuracy& t : a.within) {
    EXPECT_EQ(t.truth_observed, 6) << "k = " << t.tolerance_cells;
    EXPECT_EQ(t.truth_recalled, 6);
    EXPECT_DOUBLE_EQ(t.recall, 1.0);
  }
}

TEST(MapAccuracy, WallSeenAsFreeLowersRecallAndFreeAgreement) {
  // True wall: column 2. The estimate has its rows 0-2 occupied but rows 3-5 free. Recalled within
  // 1: rows 0-3 (4 of 6); within 2: rows 0-4 (5 of 6). Free: columns 0-1 (12) and the 3 wall
  // cells, of which 12 are truly free: 12 / 15.
  ProbabilityGrid estimate = Grid(6, 6, -1.0f);
  Column(&estimate, 0, 0, 5, 0.0f);
  Column(&estimate, 1, 0, 5, 0.0f);
  Column(&estimate, 2, 0, 2, 1.0f);
  Column(&estimate, 2, 3, 5, 0.2f);
  const MapAccuracy a = Evaluate(estimate, WallAt(2), Pose2{}, {1, 2});
  EXPECT_DOUBLE_EQ(a.within[0].precision, 1.0);
  EXPECT_EQ(a.within[0].truth_observed, 6);
  EXPECT_EQ(a.within[0].truth_recalled, 4);
  EXPECT_EQ(a.within[1].truth_recalled, 5);
  EXPECT_DOUBLE_EQ(a.within[1].recall, 5.0 / 6.0);
  EXPECT_EQ(a.estimated_free, 15);
  EXPECT_EQ(a.free_on_truth_free, 12);
  EXPECT_DOUBLE_EQ(a.free_agreement, 0.8);
}

TEST(MapAccuracy, ThresholdsClassifyCells) {
  // Truth [free, wall, wall]; estimate [0.35, 0.5, 0.65]: free, neither, occupied. The 0.5 cell is
  // no evidence, so the wall under it is not observed within 0.
  ProbabilityGrid truth = Grid(3, 1, 1.0f);
  Set(&truth, 0, 0, 0.0f);
  ProbabilityGrid estimate = Grid(3, 1, 0.5f);
  Set(&estimate, 0, 0, 0.35f);
  Set(&estimate, 2, 0, 0.65f);
  const MapAccuracy a = Evaluate(estimate, truth, Pose2{}, {0});
  EXPECT_EQ(a.estimated_occupied, 1);
  EXPECT_EQ(a.estimated_free, 1);
  EXPECT_EQ(a.truth_occupied, 2);
  EXPECT_EQ(a.within[0].truth_observed, 1);
  EXPECT_EQ(a.within[0].truth_recalled, 1);
}

TEST(MapAccuracy, FinerEstimateAndCentresOutsideTheTruth) {
  // Estimate: 0.5 m cells from x = -1, 14 x 12, free; columns 8-9 (x in [3, 4)) occupied, which is
  // the true wall's column 3 (24 cells); cell (0, 0) occupied at x = -0.75, outside the truth.
  // Columns 0-1 lie outside too: 24 cells, 23 of them free. Free compared: 168 - 25 - 23 = 120.
  ProbabilityGrid estimate = Grid(14, 12, 0.0f, 0.5, -1.0);
  Column(&estimate, 8, 0, 11, 1.0f);
  Column(&estimate, 9, 0, 11, 1.0f);
  Set(&estimate, 0, 0, 1.0f);
  const MapAccuracy a = Evaluate(estimate, WallAt(3), Pose2{}, {1});
  EXPECT_EQ(a.estimated_occupied, 25);
  EXPECT_EQ(a.estimated_occupied_outside, 1);
  EXPECT_EQ(a.within[0].matched_occupied, 24);
  EXPECT_DOUBLE_EQ(a.within[0].precision, 0.96);
  EXPECT_DOUBLE_EQ(a.within[0].recall, 1.0);
  EXPECT_EQ(a.estimated_free, 143);
  EXPECT_EQ(a.estimated_free_compared, 120);
  EXPECT_DOUBLE_EQ(a.free_agreement, 1.0);
}

TEST(MapAccuracy, EmptyOrUnknownEstimateGivesZeroAndInvalid) {
  for (const ProbabilityGrid& estimate : {Grid(0, 0, 0.0f), Grid(6, 6, -1.0f)}) {
    const MapAccuracy a = Evaluate(estimate, WallAt(3), Pose2{}, {1});
    EXPECT_EQ(a.estimated_occupied + a.estimated_free, 0);
    EXPECT_EQ(a.truth_occupied, 6);
    EXPECT_FALSE(a.free_agreement_valid);
    EXPECT_EQ(a.free_agreement, 0.0);
    EXPECT_FALSE(a.within[0].precision_valid);
    EXPECT_FALSE(a.within[0].recall_valid);
    EXPECT_EQ(a.within[0].precision, 0.0);
    EXPECT_EQ(a.within[0].recall, 0.0);
  }
  // An empty truth: the occupied cells all fall outside and never match.
  const MapAccuracy a = Evaluate(WallAt(3), Grid(0, 0, 0.0f), Pose2{}, {1});
  EXPECT_EQ(a.estimated_occupied_outside, 6);
  EXPECT_TRUE(a.within[0].precision_valid);
  EXPECT_EQ(a.within[0].precision, 0.0);
  EXPECT_FALSE(a.within[0].recall_valid);
  EXPECT_FALSE(a.free_agreement_valid);
}

TEST(MapAccuracy, RejectsInvalidInputs) {
  MapAccuracy a;
  std::string error;
  ProbabilityGrid bad = WallAt(3);
  bad.probability.pop_back();
  EXPECT_FALSE(EvaluateMapAccuracy(bad, WallAt(3), Pose2{}, {}, &a, &error));
  EXPECT_NE(error.find("estimate grid: 35 probabilities for 6 x 6"), std::string::npos) << error;
  bad = WallAt(3);
  bad.resolution = 0.0;
  EXPECT_FALSE(EvaluateMapAccuracy(WallAt(3), bad, Pose2{}, {}, &a, &error));
  EXPECT_NE(error.find("truth grid"), std::string::npos) << error;
  MapAccuracyOptions options;
  options.tolerances_cells = {1, -1};
  EXPECT_FALSE(EvaluateMapAccuracy(WallAt(3), WallAt(3), Pose2{}, options, &a, &error));
  EXPECT_NE(error.find("negative tolerance -1"), std::string::npos) << error;
  options = {};
  options.free_threshold = 0.7;
  EXPECT_FALSE(EvaluateMapAccuracy(WallAt(3), WallAt(3), Pose2{}, options, &a, &error));
  EXPECT_FALSE(EvaluateMapAccuracy(WallAt(3), WallAt(3), Pose2{NAN, 0.0, 0.0}, {}, &a, &error));
}

}  // namespace
}  // namespace testbed::slam
