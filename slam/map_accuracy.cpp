#include "slam/map_accuracy.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <utility>

namespace testbed::slam {
namespace {

using Raster = std::vector<std::uint8_t>;  // one flag per truth cell, row-major like the grid

bool CheckGrid(const ProbabilityGrid& grid, const char* name, std::string* error) {
  const auto fail = [&](const std::string& what) {
    *error = std::string("map accuracy: ") + name + " grid: " + what;
    return false;
  };
  if (grid.width < 0 || grid.height < 0) return fail("negative width or height");
  const std::size_t cells = static_cast<std::size_t>(grid.width) * grid.height;
  if (grid.probability.size() != cells) {
    return fail(std::to_string(grid.probability.size()) + " probabilities for " +
                std::to_string(grid.width) + " x " + std::to_string(grid.height) + " cells");
  }
  if (!(grid.resolution > 0.0) || !std::isfinite(grid.resolution)) {
    return fail("resolution must be positive");
  }
  if (!std::isfinite(grid.origin_x) || !std::isfinite(grid.origin_y)) {
    return fail("non-finite origin");
  }
  return true;
}

// out[i] = 1 when some in[i + j * stride] is set for |j| <= k, along lines of n elements that start
// at the `lines` offsets line * line_stride: one axis of a Chebyshev dilation, O(size) per pass.
Raster DilateAxis(const Raster& in, int n, std::size_t stride, int lines, std::size_t line_stride,
                  int k) {
  Raster out(in.size(), 0);
  std::vector<int> prefix(static_cast<std::size_t>(n) + 1);
  for (int line = 0; line < lines; ++line) {
    const std::size_t base = line * line_stride;
    for (int i = 0; i < n; ++i) prefix[i + 1] = prefix[i] + in[base + i * stride];
    for (int i = 0; i < n; ++i) {
      const int lo = std::max(0, i - k), hi = std::min(n, i + k + 1);
      out[base + i * stride] = prefix[hi] - prefix[lo] > 0;
    }
  }
  return out;
}

// Chebyshev dilation by k cells: rows then columns (the square neighbourhood is separable).
Raster Dilate(const Raster& in, int width, int height, int k) {
  const Raster rows = DilateAxis(in, width, 1, height, width, k);
  return DilateAxis(rows, height, width, width, 1, k);
}

double Fraction(std::int64_t num, std::int64_t den, bool* valid) {
  *valid = den > 0;
  return den > 0 ? static_cast<double>(num) / static_cast<double>(den) : 0.0;
}

bool CheckInputs(const ProbabilityGrid& estimate, const ProbabilityGrid& truth,
                 const Pose2& estimate_to_truth, const MapAccuracyOptions& options,
                 std::string* error) {
  if (!CheckGrid(estimate, "estimate", error) || !CheckGrid(truth, "truth", error)) return false;
  if (!(options.free_threshold >= 0.0 && options.free_threshold < options.occupied_threshold &&
        options.occupied_threshold <= 1.0)) {
    *error = "map accuracy: need 0 <= free_threshold < occupied_threshold <= 1";
    return false;
  }
  for (const int k : options.tolerances_cells) {
    if (k < 0) {
      *error = "map accuracy: negative tolerance " + std::to_string(k);
      return false;
    }
  }
  if (!std::isfinite(estimate_to_truth.x) || !std::isfinite(estimate_to_truth.y) ||
      !std::isfinite(estimate_to_truth.theta)) {
    *error = "map accuracy: non-finite alignment";
    return false;
  }
  return true;
}

// The estimate's cells in the truth's raster: which truth cells are occupied, which an estimated
// cell (known, occupied) falls in, and the truth cell of each estimated occupied cell (-1
// outside, for precision) beside the estimate cell it is; the counts go into `out`.
struct Projection {
  Raster truth_occupied, known_hit, occupied_hit;
  std::vector<std::int64_t> occupied_at, occupied_cell;
};

Projection Project(const ProbabilityGrid& estimate, const ProbabilityGrid& truth,
                   const Pose2& estimate_to_truth, const MapAccuracyOptions& options,
                   MapAccuracy* out) {
  const int tw = truth.width, th = truth.height;
  const std::size_t truth_cells = static_cast<std::size_t>(tw) * th;
  Projection r{Raster(truth_cells, 0), Raster(truth_cells, 0), Raster(truth_cells, 0), {}, {}};
  for (std::size_t i = 0; i < truth_cells; ++i) {
    r.truth_occupied[i] = truth.probability[i] >= 0.5f;
    out->truth_occupied += r.truth_occupied[i];
  }
  // Compared in the grid's float precision, so that p = 0.65f counts as occupied at 0.65.
  const float occupied_threshold = static_cast<float>(options.occupied_threshold);
  const float free_threshold = static_cast<float>(options.free_threshold);
  const double c = std::cos(estimate_to_truth.theta), s = std::sin(estimate_to_truth.theta);
  for (int row = 0; row < estimate.height; ++row) {
    const double y = estimate.origin_y + (row + 0.5) * estimate.resolution;
    for (int col = 0; col < estimate.width; ++col) {
      const float p = estimate.probability[static_cast<std::size_t>(row) * estimate.width + col];
      const bool occupied = p >= occupied_threshold;
      const bool free = p >= 0.0f && p <= free_threshold;
      if (!occupied && !free) continue;
      const double x = estimate.origin_x + (col + 0.5) * estimate.resolution;
      // Truth-frame point, then fractional truth cell coordinates (checked before the int cast).
      const double u = (estimate_to_truth.x + c * x - s * y - truth.origin_x) / truth.resolution;
      const double v = (estimate_to_truth.y + s * x + c * y - truth.origin_y) / truth.resolution;
      std::int64_t index = -1;
      if (u >= 0.0 && u < tw && v >= 0.0 && v < th) {
        index = static_cast<std::int64_t>(std::floor(v)) * tw + static_cast<std::int64_t>(u);
        r.known_hit[index] = 1;
      }
      if (occupied) {
        ++out->estimated_occupied;
        if (index < 0) ++out->estimated_occupied_outside;
        if (index >= 0) r.occupied_hit[index] = 1;
        r.occupied_at.push_back(index);
        r.occupied_cell.push_back(static_cast<std::int64_t>(row) * estimate.width + col);
      } else {
        ++out->estimated_free;
        if (index >= 0 && truth.probability[index] >= 0.0f) {
          ++out->estimated_free_compared;
          out->free_on_truth_free += !r.truth_occupied[index];
        }
      }
    }
  }
  return r;
}

// Precision and recall within k cells.
ToleranceAccuracy WithinCells(const Projection& r, int tw, int th, int k,
                              std::int64_t estimated_occupied) {
  ToleranceAccuracy t;
  t.tolerance_cells = k;
  const Raster near_truth = Dilate(r.truth_occupied, tw, th, k);
  for (std::size_t i = 0; i < r.occupied_at.size(); ++i) {
    const std::int64_t index = r.occupied_at[i];
    const bool matched = index >= 0 && near_truth[index];
    t.matched_occupied += matched;
    if (!matched) t.unmatched_cells.push_back(r.occupied_cell[i]);
  }
  t.precision = Fraction(t.matched_occupied, estimated_occupied, &t.precision_valid);
  const Raster near_known = Dilate(r.known_hit, tw, th, k);
  const Raster near_occupied = Dilate(r.occupied_hit, tw, th, k);
  for (std::size_t i = 0; i < r.truth_occupied.size(); ++i) {
    if (!r.truth_occupied[i] || !near_known[i]) continue;
    ++t.truth_observed;
    t.truth_recalled += near_occupied[i];
  }
  t.recall = Fraction(t.truth_recalled, t.truth_observed, &t.recall_valid);
  return t;
}

}  // namespace

bool EvaluateMapAccuracy(const ProbabilityGrid& estimate, const ProbabilityGrid& truth,
                         const Pose2& estimate_to_truth, const MapAccuracyOptions& options,
                         MapAccuracy* accuracy, std::string* error) {
  if (!CheckInputs(estimate, truth, estimate_to_truth, options, error)) return false;
  MapAccuracy out;
  const Projection r = Project(estimate, truth, estimate_to_truth, options, &out);
  out.free_agreement =
      Fraction(out.free_on_truth_free, out.estimated_free_compared, &out.free_agreement_valid);
  for (const int k : options.tolerances_cells)
    out.within.push_back(WithinCells(r, truth.width, truth.height, k, out.estimated_occupied));
  *accuracy = std::move(out);
  return true;
}

}  // namespace testbed::slam
