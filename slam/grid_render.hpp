// Renders a log-odds tiled grid as a ProbabilityGrid (eq. (23)), cropped to the observed cells.
#pragma once

#include "slam/rbpf.hpp"
#include "slam/tiled_grid.hpp"

namespace testbed::slam {

/// p = 1 - 1 / (1 + exp(l)) per observed cell (eq. (23)), -1 for a cell never observed; the output
/// covers the bounding box of the observed cells (an empty grid when none was).
ProbabilityGrid RenderProbabilityGrid(const TiledGrid& grid);

}  // namespace testbed::slam
