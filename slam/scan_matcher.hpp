// Scan matching against a particle's own map, eq. (11): a GMapping-style score (per return, the
// nearest occupied cell's mean hit in the 3 x 3 cells around its end point, a Gaussian of that
// distance) maximised by hill climbing from the odometry prediction; and the observation likelihood
// p(z | m, x) used by the proposal (eq. (13)-(15)) and the weights (eq. (17)).
#pragma once

#include <array>
#include <limits>
#include <vector>

#include "slam/map_update.hpp"
#include "slam/motion_model.hpp"
#include "slam/pose2.hpp"
#include "slam/prepared_scan.hpp"
#include "slam/tiled_grid.hpp"
#include "slam/window_nearest.hpp"

namespace testbed::slam {

/// Eq. (11)'s match (RbpfOptions::match; keys match_* but match_beams, which is scan's, and
/// min_score): the climb, its heading sweep, and which returns the filter matches.
struct MatcherOptions {
  /// Metres: per-return score exp(-d^2 / (2 sigma^2)). Measured (tools/bench-replay --crop full,
  /// mean ATE in m, seeds 1-16; freiburg-079 seeds 1-3) at 0.05 / 0.075: intel 0.063 / 0.059,
  /// aces 0.245 / 0.256, freiburg-079 0.072 / 0.070.
  double score_sigma = 0.075;
  double step_linear = 0.05;   ///< metres: first hill-climbing step in x and y
  double step_angular = 0.05;  ///< radians: first hill-climbing step in theta
  int refinements = 5;         ///< times the steps are halved before the climb stops
  /// Weight of log p(x | x_(k-1), u) added to the score during the climb (eq. (11) conditions on
  /// the prediction): keeps the match near the odometry where the scan does not constrain it (a
  /// corridor, a narrow or short scan) and stops a climb into a far, wrong alignment. 0 = off.
  double prior_weight = 0.0;
  /// Weight of the same prior in the heading sweep only (the sweep picks among headings up to
  /// match_sweep_max apart, where a symmetric room can score a wrong heading as well as the
  /// right one). The larger of this and prior_weight is used there. 0 = off.
  double sweep_prior_weight = 0.0;
  int max_evaluations = 200;  ///< bound on score evaluations per match
  /// GMapping's free-cell check: a cell near a return counts as its obstacle only when the cell the
  /// beam crosses just before it is not an obstacle too (walls seen from behind, clutter).
  bool front_check = false;
  /// In [0, 1]: how much of a return's distance along its surface counts, in the climb and in
  /// p(z | m, x) (the proposal and the weights), where the scan is straight around it (a normal
  /// from PrepareOptions::normal_radius; elsewhere the whole distance counts). A return just past
  /// the end of a wall the map holds so far lands a cell or two along from that end, and a pose
  /// moved back along the wall puts it on the wall: summed over a scan, a pull that shortens every
  /// step along a corridor. Across the wall the same return still fixes the heading and the
  /// distance to the wall; corners, door frames and pillars (no normal) fix the position along
  /// it. With within_reach, only the returns in the band at the end of the range (as for
  /// reach_history) are scored so: nearer, the wall runs on past them and the distance along it is
  /// as true as the one across. 1 = the plain distance (point to point); 0 = across only (point
  /// to line). Not with front_check.
  double along_weight = 1.0;
  /// Coarse-to-fine: the heading sweep and the first `coarse_levels` step sizes of the climb score
  /// with this wider sigma (metres), the rest with score_sigma. A wide kernel reaches a wall
  /// further off (loop closures, large odometry errors); a narrow one places the scan precisely.
  /// 0 = off (score_sigma throughout).
  double coarse_score_sigma = 0.0;
  int coarse_levels = 2;
  // --- the filter's use of the match (slam/rbpf_update.cpp) ---
  /// [GMapping's minimumScore] below this match score the update uses the motion model; the score
  /// sums exp(-d^2 / (2 score_sigma^2)) over the matched returns.
  double min_score = 0.0;
  double sweep_below_trans = 0.1;  ///< metres: below, sweep headings as if rot1 were +-pi
  double sweep_max = 0.6;          ///< radians: widest heading sweep before the climb
  /// Match and weigh with only the returns the scans before could have mapped (within the previous
  /// scan's farthest return, or an earlier one's, less the distance travelled since) or that land,
  /// at the pose the correlative search finds on the first kind alone, within a cell of a wall the
  /// best particle's map holds (slam/reachable_returns.hpp; reach_history below tightens that at
  /// the end of the range). A return beyond lands where the map has no wall yet, and a pose that
  /// pulls it back onto the known part of the wall scores higher, so every update pulls the path
  /// short: with the 4 m virtual scan along the simulated corridor, 3.6 % of the distance with
  /// perfect odometry and depth. On in the depth-camera profile; off by default (in its first
  /// form, with the scan's declared range as the reach, it changed little either way on the CARMEN
  /// lidar logs, docs/METHOD.md). The map still gets every return.
  bool within_reach = false;
  /// With within_reach: a return beyond the reach, in the band at the end of the sensor's range
  /// (beyond max_usable_range less the step and a cell, where the last scans' walls end), counts
  /// only where, besides landing on a wall of the live map, the map as it was a max range of travel
  /// ago has a wall in the matcher's 3 x 3 window or a scan since saw it well inside its range and
  /// field of view (slam/map_history.hpp). false: on the live map alone, where a return just past
  /// the end of a wall the last scans mapped counts too, and pulls the pose back onto it. Off: on
  /// the simulated corridor it halves the along-track error (mean ATE 0.215 -> 0.153 m, seeds
  /// 1-8), but the busy restaurant gets worse (0.072 -> 0.094 m), and each variant tried traded
  /// one scenario for another (docs/ROBUSTNESS.md, the reach rule's far returns).
  bool reach_history = false;
  /// Log-odds (< 0; 0 = off): a return that lands, at the correlative search's pose on the best
  /// particle's map, in a cell observed as free at least this surely (no obstacle, l at or below
  /// this) with no obstacle in the matcher's window around it is a body moving through seen space
  /// (slam/free_space_returns.hpp): left out of the match and the weights, and mapped without
  /// marking its cell hit. Only when the search's pose explains the scan as well as usual (score
  /// per return at least search.widen_ratio of the recent average; at the odometry's pose when no
  /// search ran): at a poor match the pose, not the world, is what moved. -2: five more crossings
  /// than hits (log_odds_free -0.4). On in the depth-camera profile (slam/rbpf_profiles.cpp); off
  /// for the lidar, whose far returns a small pose error already moves into free space.
  double free_space_log_odds = 0.0;
};

/// p(z | m, x), eq. (13)-(15), (17) (RbpfOptions::likelihood, keys likelihood_*).
struct LikelihoodOptions {
  double sigma = 0.075;  ///< metres: per-return Gaussian of the obstacle distance, > 0
  /// The weight update uses eta^(1 / this) (>= 1): the returns of a scan are not independent.
  double temperature = 10.0;
};

struct MatchResult {
  Pose2 pose;           ///< the best pose found, map frame
  double score = 0.0;   ///< its score: sum over the matched returns of exp(-d^2 / (2 sigma^2))
  int evaluations = 0;  ///< score evaluations spent
};

/// How the matcher evaluates the per-return look-up (window_nearest.hpp). Every choice gives the
/// same results to the bit; kWidest is the fastest the CPU runs (two returns a look-up in
/// eight-lane registers where it has AVX2), kFourLane one return in four lanes (tests compare).
enum class MatchKernel { kWidest, kFourLane };

class ScanMatcher {
 public:
  /// Matches against grids of `map.resolution`, a cell an obstacle by `map.occupied_log_odds`.
  explicit ScanMatcher(const MatcherOptions& options, const MapOptions& map = {},
                       const LikelihoodOptions& likelihood = {},
                       MatchKernel kernel = MatchKernel::kWidest);

  /// Score of base pose `pose` for `points` (base frame) in `grid`: in [0, points.size()].
  double Score(const TiledGrid& grid, const Pose2& pose,
               const std::vector<MatchPoint>& points) const {
    return ScoreWith(fine_table_, grid, pose, points);
  }

  /// log p(z | m, x), up to a constant that is the same for every pose and particle: the sum over
  /// `points` of -d^2 / (2 sigma^2), d capped at the search window (a return with no obstacle near
  /// it costs the cap); d is the distance Score uses (along_weight).
  double LogLikelihood(const TiledGrid& grid, const Pose2& pose,
                       const std::vector<MatchPoint>& points) const;

  /// Eq. (11): hill climbing from `start` over x, y, theta steps, halving the steps when no
  /// neighbour improves, `refinements` times. The climb maximises Score + prior_weight * prior(x)
  /// when a prior is given; MatchResult::score is the Score alone. With `heading_sweep` > 0
  /// (radians), headings within +-heading_sweep of the prior's mean (or of `start`) are tried
  /// first, every half step_angular, and the climb starts from the best of them and `start`.
  MatchResult Match(const TiledGrid& grid, const Pose2& start,
                    const std::vector<MatchPoint>& points, const MotionPrior* prior = nullptr,
                    double heading_sweep = 0.0) const;

  const MatcherOptions& options() const { return options_; }

 private:
  static constexpr int kScoreTableSize = 1024;
  using ScoreTable = std::array<float, kScoreTableSize>;  // per-return score by squared distance
  // The score; with `stop_below`, possibly a partial sum below it once the score cannot reach it.
  double ScoreWith(const ScoreTable& table, const TiledGrid& grid, const Pose2& pose,
                   const std::vector<MatchPoint>& points,
                   double stop_below = -std::numeric_limits<double>::infinity()) const;
  // Match's two stages. The best pose so far and its objective (Score + w log p, with the prior's
  // weight `w`) are in `*best` and `*best_objective`.
  // The heading sweep around the prior's mean (or `start`), scored with `table`.
  void SweepHeading(const TiledGrid& grid, const Pose2& start,
                    const std::vector<MatchPoint>& points, const MotionPrior* prior,
                    double heading_sweep, const ScoreTable& table, double w, MatchResult* best,
                    double* best_objective) const;
  // The climb: six moves a step, halved when none improves; `two_stage`: the first coarse_levels
  // step sizes with the coarse kernel, then the fine one.
  void Climb(const TiledGrid& grid, const std::vector<MatchPoint>& points, const MotionPrior* prior,
             double w, bool two_stage, MatchResult* best, double* best_objective) const;
  MatcherOptions options_;
  double resolution_;         // metres per cell of the grids matched against
  int threshold_q_;           // occupied_log_odds in fixed point
  double likelihood_factor_;  // -1 / (2 likelihood_sigma^2)
  ScoreTable fine_table_;     // score_sigma
  ScoreTable coarse_table_;   // coarse_score_sigma (a copy of fine_table_ when off)
  bool pairs_;                // two returns a look-up (MatchKernel::kWidest on an AVX2 CPU)
};

/// Squared distance, in cells^2, from world point (x, y) (metres) to the mean hit position of the
/// nearest obstacle cell (IsObstacle with `threshold`, log-odds) among the 3 x 3 cells around it;
/// kNoMatch if none.
float NearestObstacleDistance2(const TiledGrid& grid, double x, double y, float threshold);

}  // namespace testbed::slam
