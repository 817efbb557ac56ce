// DIR/grid.yaml: the expanded grid a sweep writes beside its runs, so that `testbed sweep
// --collect DIR` knows the runs, their order and their swept values whichever way they were run
// (locally, by GNU parallel, by Slurm).
#pragma once

#include <string>

#include "tools/testbed/sweep_spec.hpp"

namespace testbed::cli {

/// The grid as YAML text (name, robot, threads, swept keys, constants, every run).
std::string SweepGridYaml(const SweepGrid& grid);

/// Writes DIR/grid.yaml atomically. False with *error.
bool WriteSweepGrid(const std::string& dir, const SweepGrid& grid, std::string* error);

/// Reads DIR/grid.yaml. False with *error (file, line and key for a malformed file).
bool ReadSweepGrid(const std::string& dir, SweepGrid* grid, std::string* error);

}  // namespace testbed::cli
