// Plays a Scenario on a Simulation: drives the route with a simple waypoint follower (on the true
// pose: the controller is not under test), walks the people (mocap bodies), moves bodies at their
// times, and answers which sensor faults are active.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "sim/scenario.hpp"
#include "sim/simulation.hpp"

namespace testbed::sim {

class ScenarioRunner {
 public:
  /// Checks the scenario against the loaded scene (people are mocap bodies, moved bodies exist and
  /// are free or mocap bodies). False with *error naming the scenario file and the body.
  static bool Validate(const Scenario& scenario, const Simulation& sim, std::string* error);

  explicit ScenarioRunner(const Scenario& scenario);

  /// Call before each physics step at simulated time `now_ns`: updates people, applies due moves
  /// and, at the control rate (50 Hz), the route follower's velocity command.
  void BeforeStep(Simulation* sim);

  /// Stops the route follower (manual driving took over).
  void DisableRoute() { route_enabled_ = false; }
  bool route_done() const { return route_done_; }
  std::int64_t route_done_ns() const { return route_done_ns_; }
  int waypoints_reached() const { return reached_; }
  /// Scenario end in ns: duration_s if given, else 1 s after the route is done (INT64_MAX before).
  std::int64_t EndNs() const;
  /// Why the run cannot go on (the robot is stuck, or its route is not done within the time
  /// limit: Route::stuck_after_s, Route::time_limit_s), as a message naming the scenario, the
  /// waypoint and the pose; empty while the run is fine. Set by BeforeStep, never cleared.
  const std::string& failure() const { return failure_; }

  bool CameraDropped(std::int64_t t_ns) const;
  bool GyroDropped(std::int64_t t_ns) const;
  /// Fraction of the true wheel increments the encoders register at `t_ns` (1, 1 without a fault).
  void EncoderScales(std::int64_t t_ns, double* left, double* right) const;

  /// Position (m) and heading (rad) of a walking person at time `t_s` along its path.
  static void PersonPoseAt(const PersonPath& person, double t_s, double* x, double* y, double* yaw);

 private:
  bool FaultActive(SensorFault::Kind kind, std::int64_t t_ns, const SensorFault** which) const;
  void DriveRoute(Simulation* sim);
  void CheckProgress(const Simulation& sim, double distance_to_target);

  Scenario scenario_;
  bool route_enabled_ = true;
  bool route_done_ = false;
  std::int64_t route_done_ns_ = -1;
  std::size_t target_ = 0;  // index into the waypoints repeated `laps` times
  int reached_ = 0;
  std::vector<bool> moved_;
  std::int64_t next_control_ns_ = 0;
  // Stuck detection: the nearest the robot came to the current target, and when it last got
  // kStuckProgressM nearer (or reached a waypoint).
  double best_distance_ = 0.0;
  std::int64_t progress_ns_ = 0;
  std::size_t progress_target_ = static_cast<std::size_t>(-1);
  std::int64_t time_limit_ns_ = 0;
  std::string failure_;
};

}  // namespace testbed::sim
