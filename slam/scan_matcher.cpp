#include "slam/scan_matcher.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstddef>
#include <limits>

namespace testbed::slam {

namespace {

// Read access with the last tile cached: consecutive returns of a scan mostly fall in one tile.
class TileReader {
 public:
  explicit TileReader(const TiledGrid& grid) : grid_(grid) {}
  const GridTile* Tile(int tx, int ty) {
    if (tx != tx_ || ty != ty_ || !valid_) {
      tile_ = grid_.FindTile(tx, ty);
      tx_ = tx;
      ty_ = ty;
      valid_ = true;
    }
    return tile_;
  }

 private:
  const TiledGrid& grid_;
  const GridTile* tile_ = nullptr;
  int tx_ = 0, ty_ = 0;
  bool valid_ = false;
};

// GMapping's free-cell check (MatcherOptions::front_check): WindowNearest over the 3 x 3 cells
// around cell coordinates (u, v) (cells, continuous), where a cell counts only when the cell at
// offset (ox, oy) from it, the one the beam crosses just before it (each offset in [-2, 2]), is not
// an obstacle: a cell that does not count is passed to it as unknown.
inline float NearestFrontChecked(TileReader& reader, double u, double v, int ox, int oy,
                                 int threshold_q) {
  const int cx = FloorToInt(u), cy = FloorToInt(v);
  const float fu = static_cast<float>(u - cx), fv = static_cast<float>(v - cy);
  GridCell cells[3][4] = {};  // unknown
  const int lx = cx & kTileMask, ly = cy & kTileMask;
  const int mx = 1 + std::abs(ox), my = 1 + std::abs(oy);
  if (lx >= mx && lx <= kTileSize - 1 - mx && ly >= my && ly <= kTileSize - 1 - my) {
    // The whole window (and its front cells) lies inside one tile: index it directly.
    const GridTile* t = reader.Tile(TileOf(cx), TileOf(cy));
    if (!t) return kNoMatch;
    const int front = oy * kTileSize + ox;
    const GridCell* row = &t->cells[(ly - 1) * kTileSize + lx];
    for (int j = 0; j < 3; ++j, row += kTileSize) {
      for (int i = -1; i <= 1; ++i) {
        if (!IsObstacle(row[i + front], threshold_q)) cells[j][i + 1] = row[i];
      }
    }
  } else {
    const GridCell unknown{};
    auto cell_at = [&](int x, int y) -> const GridCell& {
      const GridTile* t = reader.Tile(TileOf(x), TileOf(y));
      return t ? t->cells[CellIndex(x, y)] : unknown;
    };
    for (int j = 0; j < 3; ++j) {
      for (int i = 0; i < 3; ++i) {
        const int x = cx + i - 1, y = cy + j - 1;
        const GridCell& cell = cell_at(x, y);
        // The front cell is looked up only for an obstacle.
        if (IsObstacle(cell, threshold_q) && !IsObstacle(cell_at(x + ox, y + oy), threshold_q)) {
          cells[j][i] = cell;
        }
      }
    }
  }
  return WindowNearest<false>({{cells[0], cells[1], cells[2]}}, fu, fv, threshold_q);
}

// The nearest obstacle among the 3 x 3 cells around cell coordinates (u, v) (cells, continuous),
// WindowNearest's distance (with kAcross, weighted as `across` says).
template <bool kAcross = false>
[[gnu::always_inline]] inline float Nearest(TileReader& reader, double u, double v, int threshold_q,
                                            const Across& across = {}) {
  const int cx = FloorToInt(u), cy = FloorToInt(v);
  const float fu = static_cast<float>(u - cx), fv = static_cast<float>(v - cy);
  const int lx = cx & kTileMask, ly = cy & kTileMask;
  if (lx >= 1 && lx <= kTileSize - 2 && ly >= 1 && ly <= kTileSize - 2) {
    // The whole window lies inside one tile: its rows are read in place. The fourth cell the
    // vector form loads after the last row's third is the tile's next cell, or, at the tile's
    // last cell, the first bytes of GridTile::hits: inside the tile either way.
    static_assert(offsetof(GridTile, hits) >= sizeof(GridTile::cells) &&
                  sizeof(GridTile::hits) >= sizeof(GridCell));
    const GridTile* t = reader.Tile(TileOf(cx), TileOf(cy));
    if (!t) return kNoMatch;
    const GridCell* row = &t->cells[(ly - 1) * kTileSize + lx - 1];
    return WindowNearest<kAcross>({{row, row + kTileSize, row + 2 * kTileSize}}, fu, fv,
                                  threshold_q, across);
  }
  // The window crosses a tile's edge: its cells copied, a never-allocated tile's as unknown.
  GridCell cells[3][4];
  for (int j = 0; j < 3; ++j) {
    for (int i = 0; i < 3; ++i) {
      const int x = cx + i - 1, y = cy + j - 1;
      const GridTile* t = reader.Tile(TileOf(x), TileOf(y));
      cells[j][i] = t ? t->cells[CellIndex(x, y)] : GridCell{};
    }
    cells[j][3] = GridCell{};
  }
  return WindowNearest<kAcross>({{cells[0], cells[1], cells[2]}}, fu, fv, threshold_q, across);
}

// The sum over the points at `pose` of f(d2), d2 the squared nearest-obstacle distance (cells^2),
// in point order (the sum is a local, so it stays in a register); with `front_check`, the front
// cell is found sqrt(2) cells back along the beam (so that it is never the end point's own cell, as
// GMapping's freeCellRatio). With f <= max_f, the sum stops early, returning the partial sum, once
// even max_f for every point left (plus a margin for float rounding) stays below `stop_below`: the
// caller only needs to know that the pose loses.
// With along_weight below 1, each point's distance along its surface (the normal's tangent) counts
// that much (WindowNearest<true>); 1: the plain distance, the only form without normals.
template <class F>
float SumOverDistances(const TiledGrid& grid, const Pose2& pose,
                       const std::vector<MatchPoint>& points, int threshold_q, bool front_check,
                       double along_weight, F&& f,
                       float stop_below = -std::numeric_limits<float>::infinity(),
                       float max_f = 0.0f) {
  constexpr float kRoundingMargin = 0.01f;  // far above the rounding of a few hundred additions
  float sum = 0.0f;
  TileReader reader(grid);
  const double inv = grid.inv_resolution();
  const double cr = std::cos(pose.theta), sr = std::sin(pose.theta);
  const double c = cr * inv, s = sr * inv;
  const double px = pose.x * inv, py = pose.y * inv;
  const std::size_t n = points.size();
  for (std::size_t k = 0; k < n; ++k) {
    if ((k & 7) == 0 && sum + static_cast<float>(n - k) * max_f + kRoundingMargin < stop_below) {
      return sum;
    }
    const MatchPoint& p = points[k];
    const double u = px + c * p.x - s * p.y, v = py + s * p.x + c * p.y;
    if (along_weight < 1.0) {
      const bool normal = p.nx != 0.0 || p.ny != 0.0;
      const Across across{static_cast<float>(cr * p.nx - sr * p.ny),
                          static_cast<float>(sr * p.nx + cr * p.ny),
                          normal ? static_cast<float>(along_weight) : 1.0f};
      assert(!front_check);  // RbpfOptionsError: not both
      sum += f(Nearest<true>(reader, u, v, threshold_q, across));
      continue;
    }
    if (!front_check) {
      sum += f(Nearest(reader, u, v, threshold_q));
      continue;
    }
    const double back = std::sqrt(2.0);  // cells
    const double fu = u - back * (cr * p.ux - sr * p.uy), fv = v - back * (sr * p.ux + cr * p.uy);
    const int ox = FloorToInt(fu) - FloorToInt(u), oy = FloorToInt(fv) - FloorToInt(v);
    assert(ox >= -2 && ox <= 2 && oy >= -2 && oy <= 2);
    sum += f(NearestFrontChecked(reader, u, v, ox, oy, threshold_q));
  }
  return sum;
}

}  // namespace

float NearestObstacleDistance2(const TiledGrid& grid, double x, double y, float threshold) {
  TileReader reader(grid);
  return Nearest(reader, x * grid.inv_resolution(), y * grid.inv_resolution(),
                 QuantiseLogOdds(threshold));
}

namespace {

// exp(-d^2 / (2 sigma^2)) tabulated over d^2 in [0, kNoMatch) cells^2 (the per-return score).
template <class Table>
void FillScoreTable(double resolution, double sigma, Table* table) {
  const double k = -0.5 * resolution * resolution / (sigma * sigma);
  const std::size_t n = table->size();
  for (std::size_t i = 0; i < n; ++i) {
    (*table)[i] = static_cast<float>(std::exp(k * (i + 0.5) * kNoMatch / n));
  }
}

}  // namespace

ScanMatcher::ScanMatcher(const MatcherOptions& options, const MapOptions& map,
                         const LikelihoodOptions& likelihood)
    : options_(options),
      resolution_(map.resolution),
      threshold_q_(QuantiseLogOdds(map.occupied_log_odds)),
      likelihood_factor_(-0.5 / (likelihood.sigma * likelihood.sigma)) {
  // IsObstacle tells a never-hit cell from a hit one only above -kMaxLogOddsQ.
  assert(threshold_q_ > -kMaxLogOddsQ);
  FillScoreTable(resolution_, options.score_sigma, &fine_table_);
  coarse_table_ = fine_table_;
  if (options.coarse_score_sigma > 0.0) {
    FillScoreTable(resolution_, options.coarse_score_sigma, &coarse_table_);
  }
}

double ScanMatcher::ScoreWith(const ScoreTable& table, const TiledGrid& grid, const Pose2& pose,
                              const std::vector<MatchPoint>& points, double stop_below) const {
  assert(grid.resolution() == resolution_);
  constexpr float kToIndex = kScoreTableSize / kNoMatch;
  // A return with no obstacle in its window adds 0 (exactly: the sum is unchanged). The table
  // falls with d2, so its first entry bounds every term.
  const float stop = stop_below < -std::numeric_limits<float>::max()
                         ? -std::numeric_limits<float>::infinity()
                         : static_cast<float>(stop_below);
  return SumOverDistances(
      grid, pose, points, threshold_q_, options_.front_check, options_.along_weight,
      [&](float d2) {
        return d2 < kNoMatch ? table[static_cast<std::size_t>(d2 * kToIndex)] : 0.0f;
      },
      stop, table[0]);
}

double ScanMatcher::LogLikelihood(const TiledGrid& grid, const Pose2& pose,
                                  const std::vector<MatchPoint>& points) const {
  const float sum = SumOverDistances(grid, pose, points, threshold_q_, options_.front_check,
                                     options_.along_weight, [](float d2) { return d2; });
  return likelihood_factor_ * grid.resolution() * grid.resolution() * sum;
}

namespace {

// The objective's prior term: weight * log p(x | x_(k-1), u); 0 without a weight.
double PriorTerm(const MotionPrior* prior, double weight, const Pose2& x) {
  return weight > 0.0 ? weight * prior->LogLikelihood(x) : 0.0;
}

}  // namespace

MatchResult ScanMatcher::Match(const TiledGrid& grid, const Pose2& start,
                               const std::vector<MatchPoint>& points, const MotionPrior* prior,
                               double heading_sweep) const {
  // The objective is Score + weight * log p(x | x_(k-1), u); the climb's weight is prior_weight.
  const double w = prior ? options_.prior_weight : 0.0;
  // The sweep and the first coarse_levels step sizes score with the coarse kernel (see options).
  const bool two_stage = options_.coarse_score_sigma > 0.0 && options_.coarse_levels > 0;
  const ScoreTable& table = two_stage ? coarse_table_ : fine_table_;
  MatchResult best{start, ScoreWith(table, grid, start, points), 1};
  double best_objective = best.score + PriorTerm(prior, w, start);
  if (heading_sweep > 0.0)
    SweepHeading(grid, start, points, prior, heading_sweep, table, w, &best, &best_objective);
  Climb(grid, points, prior, w, two_stage, &best, &best_objective);
  return best;
}

void ScanMatcher::SweepHeading(const TiledGrid& grid, const Pose2& start,
                               const std::vector<MatchPoint>& points, const MotionPrior* prior,
                               double heading_sweep, const ScoreTable& table, double w,
                               MatchResult* best, double* best_objective) const {
  // The odometry's heading is too uncertain for the climb alone (a turn on the spot): sweep the
  // heading over +-heading_sweep around the prediction's mean first, at half the climb's step.
  // The sweep scores every third point (a sparse look); the winner is re-scored in full.
  const double ws = prior ? std::max(w, options_.sweep_prior_weight) : 0.0;
  const Pose2 centre = prior ? prior->Mean() : start;
  const double step = 0.5 * options_.step_angular;
  std::vector<MatchPoint> sparse;
  sparse.reserve(points.size() / 3 + 1);
  for (std::size_t k = 0; k < points.size(); k += 3) sparse.push_back(points[k]);
  const double scale = sparse.empty() ? 0.0 : static_cast<double>(points.size()) / sparse.size();
  Pose2 sweep_best = start;
  double sweep_objective =
      scale * ScoreWith(table, grid, start, sparse) + PriorTerm(prior, ws, start);
  for (double d = -heading_sweep; d <= heading_sweep; d += step) {
    const Pose2 candidate{centre.x, centre.y, NormalizeAngle(centre.theta + d)};
    const double p = PriorTerm(prior, ws, candidate);
    const double stop =
        scale > 0.0 ? (sweep_objective - p) / scale : -std::numeric_limits<double>::infinity();
    const double o = scale * ScoreWith(table, grid, candidate, sparse, stop) + p;
    ++best->evaluations;
    if (o > sweep_objective) {
      sweep_best = candidate;
      sweep_objective = o;
    }
  }
  const double s = ScoreWith(table, grid, sweep_best, points);
  const double o = s + PriorTerm(prior, w, sweep_best);
  if (o > *best_objective) {
    *best = {sweep_best, s, best->evaluations + 1};
    *best_objective = o;
  }
}

void ScanMatcher::Climb(const TiledGrid& grid, const std::vector<MatchPoint>& points,
                        const MotionPrior* prior, double w, bool two_stage, MatchResult* best,
                        double* best_objective) const {
  const ScoreTable* table = two_stage ? &coarse_table_ : &fine_table_;
  auto to_fine = [&] {
    // Leaving the coarse stage: the objective of the pose reached, with the fine kernel.
    table = &fine_table_;
    best->score = ScoreWith(*table, grid, best->pose, points);
    *best_objective = best->score + PriorTerm(prior, w, best->pose);
    ++best->evaluations;
  };
  double lin = options_.step_linear, ang = options_.step_angular;
  int refinement = 0;
  int came_from = -1;  // the move that undoes the last accepted one: its pose was just left
  while (refinement < options_.refinements && best->evaluations < options_.max_evaluations) {
    if (table != &fine_table_ && refinement >= options_.coarse_levels) {
      to_fine();
      came_from = -1;
    }
    const Pose2 moves[6] = {{lin, 0, 0},  {-lin, 0, 0}, {0, lin, 0},
                            {0, -lin, 0}, {0, 0, ang},  {0, 0, -ang}};
    Pose2 step_best = best->pose;
    double step_score = best->score, step_objective = *best_objective;
    int step_move = -1;
    for (int k = 0; k < 6; ++k) {
      if (k == came_from) continue;
      const Pose2& m = moves[k];
      const Pose2 candidate{best->pose.x + m.x, best->pose.y + m.y,
                            NormalizeAngle(best->pose.theta + m.theta)};
      // A candidate that cannot beat the step's best is not scored to the end.
      const double p = PriorTerm(prior, w, candidate);
      const double s = ScoreWith(*table, grid, candidate, points, step_objective - p);
      const double o = s + p;
      ++best->evaluations;
      if (o > step_objective) {
        step_objective = o;
        step_score = s;
        step_best = candidate;
        step_move = k;
      }
    }
    if (step_objective > *best_objective) {
      best->pose = step_best;
      best->score = step_score;
      *best_objective = step_objective;
      came_from = step_move ^ 1;  // moves come in opposite pairs: 0/1, 2/3, 4/5
    } else {
      lin *= 0.5;
      ang *= 0.5;
      ++refinement;
      came_from = -1;
    }
  }
  if (table != &fine_table_) to_fine();  // MatchResult::score is always the fine Score
}

}  // namespace testbed::slam
