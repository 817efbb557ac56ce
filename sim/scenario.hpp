// A scenario: what happens during a simulated run. The robot follows a route of waypoints, people
// (mocap bodies) walk along paths, bodies are moved at given times, and sensor faults are injected
// in time intervals. Parsed from scenarios/*.yaml; see scenarios/README.md for the format.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace testbed::sim {

/// A point in the world (scene) frame, metres.
struct Point2 {
  double x = 0.0;
  double y = 0.0;
};

/// The robot's route: waypoints visited in order by a pure-pursuit-like controller driven by the
/// true pose (the controller is not under test; the SLAM only sees the sensors).
struct Route {
  std::vector<Point2> waypoints;  ///< world frame, metres; empty: no route (robot stays put)
  double speed = 0.4;             ///< m/s, cruise speed
  double max_turn_rate = 1.0;     ///< rad/s
  double tolerance = 0.15;        ///< m, a waypoint counts as reached within this distance
  int laps = 1;                   ///< times the waypoint list is driven (>1: closes the loop again)
  /// s: the run fails ("stuck") when the robot got no nearer its current waypoint by
  /// kStuckProgressM for this long (wheels spinning against an obstacle, a route it cannot drive).
  double stuck_after_s = 15.0;
  /// s: the run fails when the route is not done by then; 0: automatic, 3 x the route's length at
  /// `speed` + 60 s (turns in place and slow-downs stay well inside it).
  double time_limit_s = 0.0;
};

/// m: what counts as progress toward a waypoint for Route::stuck_after_s.
inline constexpr double kStuckProgressM = 0.05;

/// What a run of the scenario must achieve (`expect:` in the file); a limit that is not given is
/// not checked (has_* false). Checked by `testbed run`, which exits non-zero when one fails.
struct Expectations {
  bool has_ate_rmse_max = false;
  double ate_rmse_max_m = 0.0;  ///< m, SLAM ATE RMSE against ground truth
  bool has_final_error_max = false;
  double final_error_max_m = 0.0;  ///< m, position error of the last pose after the ATE alignment
  bool has_map_precision_min = false;
  double map_precision_min = 0.0;  ///< [0, 1], occupied cells within 2 cells of a true wall
  bool has_map_recall_min = false;
  double map_recall_min = 0.0;  ///< [0, 1], seen true walls within 2 cells of a mapped one
  /// Cells mapped occupied farther than 0.5 m from every true wall (after the ATE alignment): a
  /// wall mapped twice (a loop not closed, a doubled corridor) or where there is none.
  bool has_far_occupied_cells_max = false;
  double far_occupied_cells_max = 0.0;
  bool has_real_time_factor_min = false;
  double real_time_factor_min = 0.0;  ///< sensor seconds per wall second of the whole run
  /// Loop closure (docs/LOOP_CLOSURE.md), scored against the truth: loops the filter used that were
  /// false (their relative pose off the true one), and true loops it used.
  bool has_false_loops_max = false;
  double false_loops_max = 0.0;
  bool has_true_loops_min = false;
  double true_loops_min = 0.0;
};

/// A person walking: a mocap body moved along a polyline at constant speed.
struct PersonPath {
  std::string body;          ///< MJCF body name (must be a mocap body)
  std::vector<Point2> path;  ///< world frame, metres, >= 2 points
  double speed = 0.8;        ///< m/s
  double start_s = 0.0;      ///< s, when the person starts walking
  bool pingpong = false;     ///< false: loop back to the first point; true: walk back and forth
};

/// A body teleported at a time (e.g. a chair pushed aside): a free or mocap body set to a pose.
struct BodyMove {
  std::string body;         ///< MJCF body name (free joint or mocap)
  double at_s = 0.0;        ///< s, simulated time of the move
  double x = 0.0, y = 0.0;  ///< m, new position (height kept)
  double yaw = 0.0;         ///< rad, new heading about +z
};

/// A sensor fault active in [from_s, to_s).
struct SensorFault {
  enum class Kind { kCameraDrop, kEncoderSlip, kGyroDropout };
  Kind kind = Kind::kCameraDrop;
  double from_s = 0.0;  ///< s
  double to_s = 0.0;    ///< s
  /// kEncoderSlip only: which wheel ("left", "right", "both") and the fraction of its true
  /// increment the encoder reports (0: counter frozen, 0.5: half the travel).
  std::string wheel = "both";
  double scale = 0.0;
};

struct Scenario {
  std::string file;     ///< the YAML it came from (for messages)
  std::string scene;    ///< MJCF scene path, resolved against the YAML's folder
  std::string profile;  ///< robot profile path (empty: built-in default profile)
  /// Robot file `testbed run` uses when given no --robot (resolved against the YAML's folder);
  /// empty: --robot is required.
  std::string robot;
  double duration_s =
      0.0;  ///< s, run length, at most kMaxDurationS; 0: until the route is done (+ 1 s)
  bool has_start = false;  ///< start pose given (else the scene's `robot_start`)
  double start_x = 0.0, start_y = 0.0, start_yaw = 0.0;  ///< m, m, rad
  Route route;
  std::vector<PersonPath> people;
  std::vector<BodyMove> moves;
  std::vector<SensorFault> faults;
  Expectations expect;
};

/// s: the longest run a scenario may ask for (a day; keeps every time in ns far from overflow).
inline constexpr double kMaxDurationS = 86400.0;

/// m: the route's length from the start (or its first waypoint, without a start) through every
/// waypoint, `laps` times.
double RouteLength(const Scenario& scenario);

/// Parses a scenario YAML. Unknown keys, missing required keys and impossible values are errors
/// naming the file, the line and the key. Relative paths (scene, profile) are resolved against the
/// YAML's folder.
bool LoadScenario(const std::string& path, Scenario* out, std::string* error);

/// Same, from YAML text; `file` names it in messages and `base_dir` resolves relative paths.
bool ParseScenario(const std::string& text, const std::string& file, const std::string& base_dir,
                   Scenario* out, std::string* error);

}  // namespace testbed::sim
