#include "hal/grid_map_io.hpp"

#include <filesystem>

#include "hal/atomic_file.hpp"
#include "hal/text_number.hpp"

namespace testbed::hal {

std::string FormatPgm(const slam::ProbabilityGrid& grid, const GridMapWriteOptions& options) {
  std::string out = "P5\n# testbed map, resolution " + FormatDouble(grid.resolution) + " m/cell\n" +
                    std::to_string(grid.width) + " " + std::to_string(grid.height) + "\n255\n";
  const std::size_t header = out.size();
  out.resize(header + static_cast<std::size_t>(grid.width) * static_cast<std::size_t>(grid.height));
  std::size_t k = header;
  // Compared in float, the grid's type, so that a cell of exactly 0.65f counts as 0.65.
  const float occupied = static_cast<float>(options.occupied_thresh);
  const float free = static_cast<float>(options.free_thresh);
  for (int row = grid.height - 1; row >= 0; --row) {
    for (int col = 0; col < grid.width; ++col) {
      const float p = grid.probability[static_cast<std::size_t>(row) * grid.width + col];
      unsigned char pixel = 205;
      if (p >= occupied) {
        pixel = 0;
      } else if (p >= 0.0f && p <= free) {
        pixel = 254;
      }
      out[k++] = static_cast<char>(pixel);
    }
  }
  return out;
}

slam::ProbabilityGrid GridOrOneUnknownCell(const slam::ProbabilityGrid& grid) {
  if (grid.width > 0 && grid.height > 0) return grid;
  slam::ProbabilityGrid one;
  one.resolution = grid.resolution > 0 ? grid.resolution : one.resolution;
  one.width = one.height = 1;
  one.probability = {-1.0f};
  return one;
}

std::string FormatMapYaml(const slam::ProbabilityGrid& grid, const std::string& image,
                          const GridMapWriteOptions& options) {
  return "image: " + image + "\nresolution: " + FormatDouble(grid.resolution) + "\norigin: [" +
         FormatDouble(grid.origin_x) + ", " + FormatDouble(grid.origin_y) +
         ", 0.0]\nnegate: 0\noccupied_thresh: " + FormatDouble(options.occupied_thresh) +
         "\nfree_thresh: " + FormatDouble(options.free_thresh) + "\n";
}

bool WriteGridMap(const std::string& pgm_path, const std::string& yaml_path,
                  const slam::ProbabilityGrid& grid, std::string* error,
                  const GridMapWriteOptions& options) {
  if (grid.width <= 0 || grid.height <= 0 || !(grid.resolution > 0.0) ||
      grid.probability.size() != static_cast<std::size_t>(grid.width) * grid.height) {
    *error = pgm_path + ": cannot write the map: empty grid, bad resolution or " +
             std::to_string(grid.probability.size()) + " cells for " + std::to_string(grid.width) +
             " x " + std::to_string(grid.height);
    return false;
  }
  const std::filesystem::path pgm(pgm_path), yaml(yaml_path);
  const std::string image =
      pgm.parent_path() == yaml.parent_path() ? pgm.filename().string() : pgm_path;
  return WriteFileAtomically(pgm_path, FormatPgm(grid, options), error) &&
         WriteFileAtomically(yaml_path, FormatMapYaml(grid, image, options), error);
}

}  // namespace testbed::hal
