#include "slam/scan_matcher.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstddef>
#include <limits>

#include "slam/scan_distances.hpp"

namespace testbed::slam {

using scan_distances::Nearest;
using scan_distances::SumOverDistances;
using scan_distances::TileReader;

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
                         const LikelihoodOptions& likelihood, MatchKernel kernel)
    : options_(options),
      resolution_(map.resolution),
      threshold_q_(QuantiseLogOdds(map.occupied_log_odds)),
      likelihood_factor_(-0.5 / (likelihood.sigma * likelihood.sigma)),
#if defined(TESTBED_WINDOW_NEAREST_AVX2)
      pairs_(kernel == MatchKernel::kWidest && __builtin_cpu_supports("avx2")) {
#else
      pairs_(false) {
  (void)kernel;
#endif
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
      grid, pose, points, threshold_q_, options_.front_check, options_.along_weight, pairs_,
      [&](float d2) {
        return d2 < kNoMatch ? table[static_cast<std::size_t>(d2 * kToIndex)] : 0.0f;
      },
      stop, table[0]);
}

double ScanMatcher::LogLikelihood(const TiledGrid& grid, const Pose2& pose,
                                  const std::vector<MatchPoint>& points) const {
  const float sum = SumOverDistances(grid, pose, points, threshold_q_, options_.front_check,
                                     options_.along_weight, pairs_, [](float d2) { return d2; });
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
