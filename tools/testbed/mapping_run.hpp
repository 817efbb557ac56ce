// One mapping run with its outputs, shared by `testbed map` (any robot file) and `testbed run` (a
// scenario): builds the robot, runs hal::RunMapping, scores the result against the backend's
// ground truth (trajectory and, in the simulation, the map against the scene's true walls) and
// writes every output, also when the run fails part-way (the error is then reported and the exit
// code is 1, but what was mapped is kept).
//
// Outputs in `out`: trajectory.txt, odometry.txt (+ groundtruth.txt) as `t x y theta`; the same as
// trajectory.tum, odometry.tum, groundtruth.tum (TUM RGB-D format, for evo); map.pgm + map.yaml;
// updates.csv; metrics.json; report.png when built with the simulation (OpenCV).
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "hal/mapping_loop.hpp"
#include "hal/robot_config.hpp"
#include "slam/map_accuracy.hpp"
#include "slam/trajectory_eval.hpp"
#include "tools/testbed/args.hpp"

namespace testbed::cli {

struct MappingRunRequest {
  std::string command;  ///< "map" or "run": prefixes every message ("testbed run: ...")
  hal::RobotConfig config;
  hal::MappingOptions options;
  std::uint64_t seed = 1;  ///< the seed reported in metrics.json (the user's --seed)
  std::string out;         ///< output folder (created if missing)
  /// s of sensor time the run is expected to last, for the progress line's ETA; 0: unknown.
  double expected_sensor_s = 0.0;
  /// Title lines for report.png (e.g. the scenario and seed); the figures are added to them.
  std::string title;
  /// s without a scan read or processed before the run is ended as hung (StopWatcher); 0: never.
  /// The run then still writes every output but report.png, as of the last scan it mapped.
  double watchdog_s = 60.0;
  /// `--bad-stamps auto`: options.bad_stamps is the robot's (Robot::AutoBadStamps).
  bool bad_stamps_auto = true;
  /// `--scans-log`: also write scans.clf, the processed scans with their odometry (PeerScanLog).
  bool scans_log = false;
};

/// The options `testbed map` and `testbed run` share: --seed, --duration, --threads, --set (its
/// help: `set_example`, e.g. "scan.beams=90"), --watchdog, --bad-stamps, --scans-log.
void AddMappingRunOptions(Args* args, const std::string& set_example);
/// Reads them into `request` (the --set values stay in `args`); false (after printing the error)
/// on a bad value.
bool ReadMappingRunOptions(const Args& args, MappingRunRequest* request);

/// The run's figures, for the caller's checks (`testbed run`'s expectations).
struct MappingRunFigures {
  bool ok = false;    ///< no error (device, filter, stuck robot)
  std::string error;  ///< why not, when !ok
  std::string ended;  ///< "end of stream", "duration", "interrupted" or "error"
  long scans_read = 0;
  double sensor_seconds = 0.0;
  double wall_seconds = 0.0;      ///< the whole run: building the robot, mapping, scoring, writing
  double real_time_factor = 0.0;  ///< sensor_seconds / wall_seconds
  bool scored = false;            ///< ground truth known: the trajectory figures are set
  slam::TrajectoryErrors slam, odometry;
  double final_error_m = 0.0;  ///< m, |T p_est - p_gt| at the last pose (T: the ATE alignment)
  double odometry_final_error_m = 0.0;  ///< m, the same for the odometry (its own alignment)
  bool map_scored = false;              ///< the backend knows its world: `map` is set
  slam::MapAccuracy map;
  /// Loop closure ran and the truth scored its loops: the loops the filter used, true and false.
  bool loops_scored = false;
  long true_loops = 0, false_loops = 0;
  /// The loops the filter used, for report.png: the two scans' stamps; `correct` when scored.
  struct UsedLoop {
    std::int64_t from_stamp_ns = 0, to_stamp_ns = 0;
    bool scored = false, correct = false;
  };
  std::vector<UsedLoop> used_loops;
};

/// Metres: the map's third tolerance (after one and two cells). A cell mapped occupied farther
/// than this from every true wall is a wall mapped twice (a doubled corridor) or a phantom.
constexpr double kFarWallM = 0.5;

/// Cells mapped occupied farther than kFarWallM from every true wall (`map_occupied_beyond_0.5m`,
/// the expectation far_occupied_cells_max); false when the map was not scored at that tolerance.
bool FarOccupiedCells(const MappingRunFigures& f, std::int64_t* cells);

/// One --seed drives the filter and the simulation: the filter's streams take `seed` itself, the
/// simulation's `sim.seed` a seed derived from it (slam::DeriveStreamSeed), unless the robot file
/// or a --set gives sim.seed (then that wins, and a note says so). No-op without a sim section.
void SeedSimulation(std::uint64_t seed, hal::RobotConfig* config, const std::string& command);

/// Runs and writes the outputs. `extra_metrics` (may be null) returns more members for
/// metrics.json, each as `,\n  "key": value`, from the figures (e.g. the expectations' verdicts).
/// Returns the exit code: 0 when the run ended without error and every output was written,
/// 1 otherwise (a message is printed for each problem).
int RunMappingAndWrite(const MappingRunRequest& request,
                       const std::function<std::string(const MappingRunFigures&)>& extra_metrics,
                       MappingRunFigures* figures);

}  // namespace testbed::cli
