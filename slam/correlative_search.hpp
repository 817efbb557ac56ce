// A wide-basin search for eq. (11), run before the local hill climb: an exhaustive correlative
// search (Olson, "Real-time correlative scan matching", 2009) over a window of poses sized from the
// motion model's uncertainty for the step, scored on a smoothed likelihood field built once from
// one map. The climb alone converges only within a step or two of the truth; a real robot's
// odometry over a 1 m / 0.5 rad update (or a turn with laser-odometry latency) is off by more than
// that.
#pragma once

#include <vector>

#include "slam/motion_model.hpp"
#include "slam/pose2.hpp"
#include "slam/prepared_scan.hpp"
#include "slam/tiled_grid.hpp"

namespace testbed::slam {

/// exp(-d^2 / (2 sigma^2)) of the distance d from each cell centre to the nearest obstacle cell
/// centre (IsObstacle), over a rectangle of cells; 0 where no obstacle lies within 3 sigma.
struct LikelihoodField {
  int min_cx = 0, min_cy = 0;  ///< cell coordinates of field cell (0, 0)
  int width = 0, height = 0;   ///< cells
  double resolution = 0.05;    ///< metres per cell (the map's)
  std::vector<float> value;    ///< row-major, in [0, 1]
};

/// The field of `grid`'s obstacles (log-odds above `threshold_q`) within the world rectangle
/// [min_x, max_x] x [min_y, max_y] (metres), with kernel width `sigma` (metres).
LikelihoodField BuildLikelihoodField(const TiledGrid& grid, int threshold_q, double min_x,
                                     double min_y, double max_x, double max_y, double sigma);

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
/// `prior_weight` * prior.LogLikelihood(pose). Returns the best.
CorrelativeResult CorrelativeSearch(const LikelihoodField& field,
                                    const std::vector<MatchPoint>& points, const Pose2& centre,
                                    const CorrelativeWindow& window, const MotionPrior& prior,
                                    double prior_weight);

}  // namespace testbed::slam
