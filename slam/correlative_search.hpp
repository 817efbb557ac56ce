// A wide-basin search for eq. (11), run before the local hill climb: an exhaustive correlative
// search (Olson, "Real-time correlative scan matching", 2009) over a window of poses sized from the
// motion model's uncertainty for the step, scored on a smoothed likelihood field built once from
// one map. The climb alone converges only within a step or two of the truth; a real robot's
// odometry over a 1 m / 0.5 rad update (or a turn with laser-odometry latency) is off by more than
// that.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <vector>

#include "slam/motion_model.hpp"
#include "slam/pose2.hpp"
#include "slam/prepared_scan.hpp"
#include "slam/thread_pool.hpp"
#include "slam/tiled_grid.hpp"

namespace testbed::slam {

/// exp(-d^2 / (2 sigma^2)) of the distance d from each field cell's centre to the nearest obstacle
/// (IsObstacle) field cell's centre, over a rectangle of field cells; 0 where no obstacle lies
/// within 3 sigma. A field cell is `factor` x `factor` map cells (a coarser field for the first,
/// wide level of the search).
struct LikelihoodField {
  int min_cx = 0, min_cy = 0;  ///< field-cell coordinates of field cell (0, 0)
  int width = 0, height = 0;   ///< field cells
  double resolution = 0.05;    ///< metres per field cell (the map's times factor)
  std::vector<float> value;    ///< row-major, in [0, 1]
};

/// The field of `grid`'s obstacles (log-odds above `threshold_q`) within the world rectangle
/// [min_x, max_x] x [min_y, max_y] (metres), kernel width `sigma` (metres), field cells of
/// `factor` map cells (>= 1). With a `pool`, bands of rows are built on its threads; the field is
/// the same.
LikelihoodField BuildLikelihoodField(const TiledGrid& grid, int threshold_q, double min_x,
                                     double min_y, double max_x, double max_y, double sigma,
                                     int factor = 1, ThreadPool* pool = nullptr);

struct CorrelativeWindow {
  double linear = 0.3;         ///< metres: x and y searched within +-linear of the centre
  double angular = 0.3;        ///< radians: heading searched within +-angular
  double step_linear = 0.05;   ///< metres, a multiple of the field's resolution
  double step_angular = 0.01;  ///< radians
};

struct CorrelativeResult {
  Pose2 pose;              ///< the best pose of the window, map frame
  double objective = 0.0;  ///< its field score plus prior_weight * log prior
  int evaluated = 0;       ///< poses scored
};

/// Scores every pose of the window around `centre` (x, y on a lattice of step_linear, heading of
/// step_angular): the sum over `points` (base frame) of the field at their cells, plus
/// `prior_weight` * prior.LogLikelihood(pose). Returns the best (the first of equals, headings
/// from the lowest). With a `pool`, runs of headings are searched on its threads; the result is
/// the same.
CorrelativeResult CorrelativeSearch(const LikelihoodField& field,
                                    const std::vector<MatchPoint>& points, const Pose2& centre,
                                    const CorrelativeWindow& window, const MotionPrior& prior,
                                    double prior_weight, ThreadPool* pool = nullptr);

/// The wide-basin search before the climb (RbpfOptions::search, keys search_*): once per update
/// on the best particle's map; each particle then climbs from the better of its motion-model
/// sample and its own previous pose moved by the correction found.
struct SearchOptions {
  /// Metres: likelihood-field kernel of the fine level (0 = no search); the coarse level uses
  /// twice this on cells of twice the resolution, with a lattice step of one such cell.
  double kernel_sigma = 0.1;
  double window_sigmas = 3.0;  ///< window half-width in the step's motion standard deviations
  double min_linear = 0.1;     ///< metres: bounds of the window's half-width in x and y
  double max_linear = 1.0;     ///< metres
  double min_angular = 0.1;    ///< radians: bounds of its half-width in heading
  double max_angular = 1.0;    ///< radians
  double range = 10.0;         ///< metres: the returns searched (all if fewer than 10 are)
  double prior_weight = 1.0;   ///< weight of log p(x | x_(k-1), u) beside the field score
  /// Lost-filter recovery (the filter's, slam/rbpf_update.cpp): when the search's best pose
  /// explains less than this fraction of what the scans of the previous updates explained (its
  /// score per return against their moving average), the filter is taken to have lost its pose,
  /// and the search runs again over every heading and +-recover_linear. 0 = never.
  double recover_ratio = 0.5;
  /// The recovery's pose replaces the first search's only when it explains at least this fraction
  /// of the average: as much as a normal update does (a wrong jump breaks the map for good, so it
  /// must be as certain as a good match, not only better than a bad one).
  double recover_accept = 0.8;
  double recover_linear = 1.5;  ///< metres: half-width in x and y of the whole-circle search
  /// The motion model too sure of a step (the filter's, slam/rbpf_update.cpp): when the search's
  /// best pose explains less than this fraction of the moving average, and the step's window is
  /// its sigmas' own (neither half-width clamped to max_linear / max_angular: a long step's
  /// clamped window widened would only add aliases), the search runs again over a window
  /// `widen_factor` times wider (heading bound raised to `widen_max_angular`), and takes that
  /// pose when it recovers at least half of the score the first one lacked. 0 = never.
  /// 0.8: on freiburg-079 with the harsh noise family (tuning seeds 1-2), most updates that went
  /// wrong explained 0.5-0.8 of the average, where the true pose, outside the window, explained
  /// 0.93-0.99 of the scan (docs/RECOVERY.md).
  double widen_ratio = 0.8;
  double widen_factor = 2.0;        ///< >= 1
  double widen_max_angular = M_PI;  ///< radians, in (0, pi]
};

/// Half-widths of the step's window before SearchOptions' bounds clamp them: `window_sigmas`
/// standard deviations of the step's motion covariance, in x and y (metres, the wider axis) and in
/// heading (radians).
struct WindowSigmas {
  double linear = 0.0;
  double angular = 0.0;
};
WindowSigmas StepWindowSigmas(const Eigen::Matrix3d& step_covariance, const SearchOptions& options);

struct SearchResult {
  Pose2 correction;  ///< the best pose as a motion from prior.Previous() (in its frame)
  /// Fine field score per return searched at that pose, in [0, 1]: how much of the scan the map
  /// explains there (1: every return on an obstacle cell's centre).
  double score_fraction = 0.0;
  int evaluated = 0;  ///< poses scored over all levels
};

/// Eq. (11) over a wide window, coarse to fine: level 1 searches the window the step's motion
/// covariance `step_covariance` (relative pose, frame of prior.Previous()) gives, on a field of
/// cells of twice `map`'s size and twice the kernel; level 2 searches one coarse step around its
/// best at the map's resolution. With `whole_circle`, a level 0 first searches every heading and
/// +-recover_linear in x and y on a field of four times the cell size and kernel, and level 1
/// searches one level-0 step around its best: the search of a filter that has lost its heading.
/// The result's correction is a motion from prior.Previous() (map frame of `map`) that any
/// particle can apply to its own previous pose.
SearchResult SearchMotionCorrection(const TiledGrid& map, int threshold_q, const MotionPrior& prior,
                                    const Eigen::Matrix3d& step_covariance,
                                    const std::vector<MatchPoint>& match_points,
                                    const SearchOptions& options, bool whole_circle = false,
                                    ThreadPool* pool = nullptr);

}  // namespace testbed::slam
