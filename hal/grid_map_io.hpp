// Writes a slam::ProbabilityGrid as a ROS map_server map: an 8-bit binary PGM (P5) and its YAML
// (image, resolution, origin, negate, occupied_thresh, free_thresh). Trinary, as map_saver writes
// it: p >= occupied_thresh -> 0 (black), 0 <= p <= free_thresh -> 254 (white), anything else (never
// observed, or in between) -> 205 (unknown). The PGM's first row is the map's top (highest y), so
// the grid's rows are written in reverse order.
#pragma once

#include <string>

#include "slam/rbpf.hpp"

namespace testbed::hal {

struct GridMapWriteOptions {
  double occupied_thresh = 0.65;  ///< probability at or above which a cell is drawn occupied
  double free_thresh = 0.196;     ///< probability at or below which a cell is drawn free
};

/// `grid`, or, when it is empty (a run that mapped nothing: no scan had a return), one unknown cell
/// at the origin, so that a run's map files always exist.
slam::ProbabilityGrid GridOrOneUnknownCell(const slam::ProbabilityGrid& grid);

/// The PGM bytes (header + pixels) for `grid`.
std::string FormatPgm(const slam::ProbabilityGrid& grid, const GridMapWriteOptions& options = {});

/// The YAML text that describes the image `image` for `grid`.
std::string FormatMapYaml(const slam::ProbabilityGrid& grid, const std::string& image,
                          const GridMapWriteOptions& options = {});

/// Writes `pgm_path` and `yaml_path` (each atomically); the YAML names the image by its file name
/// when both sit in the same folder, else by `pgm_path` as given. Returns false with `*error` on
/// failure (including an empty grid or a probability vector of the wrong size).
bool WriteGridMap(const std::string& pgm_path, const std::string& yaml_path,
                  const slam::ProbabilityGrid& grid, std::string* error,
                  const GridMapWriteOptions& options = {});

}  // namespace testbed::hal
