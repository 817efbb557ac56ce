// A ground-truth occupancy grid of a scene: the cells that the scene's geoms occupy within a height
// band, which is what a virtual laser scan taken in that band can see. Rasterised from the geoms'
// exact shapes in their current poses (mjData after mj_forward / mj_kinematics).
//
// A cell is occupied (probability 1) when a geom's intersection with the slab
// band_min_z <= z <= band_max_z covers some positive area of the cell's square (touching its border
// is not enough, so a wall from x = 1.0 to 1.2 m fills exactly 4 cells of 5 cm); every other cell
// is free (0). Shapes: boxes exactly (the slab cut of an oriented box is a convex polygon);
// cylinders, spheres, capsules with a vertical axis exactly (the cut is a disc); tilted ones and
// ellipsoids by a circumscribed polyhedron with `round_segments` sides, which can overstate their
// footprint by r (1 / cos(pi / round_segments) - 1) (0.5 % of the radius at 32). Planes are ignored
// (floors); meshes and height fields are not rasterised and are reported in `skipped_geoms`.
#pragma once

#include <mujoco/mujoco.h>

#include <string>
#include <vector>

#include "slam/rbpf.hpp"

namespace testbed::sim {

struct GroundTruthGridOptions {
  double resolution = 0.05;  ///< m per cell (the RBPF's default map resolution)
  double band_min_z = 0.05;  ///< m above the world's z = 0 (the floor): lowest height seen
  double band_max_z = 1.2;   ///< m: highest height seen (the scan band of hal::DepthToScanOptions)
  /// Bodies whose whole subtrees are left out: the robot itself ("base" in
  /// models/service_robot.xml). Names that are not bodies of the model are an error.
  std::vector<std::string> exclude_bodies = {"base"};
  /// Geom groups rasterised (MJCF group 0..5): by default those MuJoCo renders, so the grid shows
  /// what the depth camera can see.
  bool groups[6] = {true, true, true, false, false, false};
  /// Grid extent: when `auto_extent`, the bounding box of the rasterised geoms plus `margin_m`;
  /// otherwise the rectangle [origin_x, origin_x + width * resolution) x [origin_y, ...).
  bool auto_extent = true;
  double margin_m = 0.5;    ///< m, auto_extent only
  double origin_x = 0.0;    ///< m, world x of the grid's lower-left corner (auto_extent = false)
  double origin_y = 0.0;    ///< m
  int width = 0;            ///< cells along x (auto_extent = false)
  int height = 0;           ///< cells along y
  int round_segments = 32;  ///< polygon sides for tilted round shapes (>= 8)
};

struct GroundTruthGrid {
  slam::ProbabilityGrid grid;              ///< 0 free, 1 occupied; row 0 at the lowest y
  int rasterised_geoms = 0;                ///< geoms that cut the band and were drawn
  std::vector<std::string> skipped_geoms;  ///< meshes and height fields in the band, by name or id
};

/// Rasterises the geoms of `model` in the poses of `data`. Returns false with `*error` for invalid
/// options (non-positive resolution, empty band, unknown excluded body, empty fixed extent, or an
/// extent of more than 10^8 cells).
bool RasterizeGroundTruthGrid(const mjModel* model, const mjData* data,
                              const GroundTruthGridOptions& options, GroundTruthGrid* out,
                              std::string* error);

}  // namespace testbed::sim
