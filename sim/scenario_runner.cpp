#include "sim/scenario_runner.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace testbed::sim {
namespace {

constexpr std::int64_t kControlPeriodNs = 20'000'000;  // 50 Hz route follower
constexpr double kHeadingGain = 2.0;                   // rad/s per rad of heading error

std::int64_t SecondsToNs(double s) { return static_cast<std::int64_t>(std::llround(s * 1e9)); }

}  // namespace

bool ScenarioRunner::Validate(const Scenario& scenario, const Simulation& sim, std::string* error) {
  for (const PersonPath& p : scenario.people) {
    if (!sim.IsMocapBody(p.body)) {
      *error = scenario.file + ": people: body '" + p.body + "' is not a mocap body of scene '" +
               scenario.scene + "'";
      return false;
    }
  }
  for (const BodyMove& m : scenario.moves) {
    const int b = mj_name2id(sim.model(), mjOBJ_BODY, m.body.c_str());
    const bool mocap = b >= 0 && sim.model()->body_mocapid[b] >= 0;
    const bool free_body = b >= 0 && sim.model()->body_jntnum[b] == 1 &&
                           sim.model()->jnt_type[sim.model()->body_jntadr[b]] == mjJNT_FREE;
    if (!mocap && !free_body) {
      *error = scenario.file + ": moves: body '" + m.body +
               "' is not a free or mocap body of scene '" + scenario.scene + "'";
      return false;
    }
  }
  return true;
}

ScenarioRunner::ScenarioRunner(const Scenario& scenario)
    : scenario_(scenario), moved_(scenario.moves.size(), false) {
  if (scenario_.route.waypoints.empty()) route_enabled_ = false;
  const Route& r = scenario_.route;
  const double limit_s =
      r.time_limit_s > 0.0 ? r.time_limit_s : 3.0 * RouteLength(scenario_) / r.speed + 60.0;
  time_limit_ns_ = SecondsToNs(std::min(limit_s, kMaxDurationS));
}

void ScenarioRunner::CheckProgress(const Simulation& sim, double distance_to_target) {
  const std::int64_t now = sim.NowNs();
  if (target_ != progress_target_ || distance_to_target < best_distance_ - kStuckProgressM) {
    progress_target_ = target_;
    best_distance_ = distance_to_target;
    progress_ns_ = now;
  }
  const Route& r = scenario_.route;
  const Point2& w = r.waypoints[target_ % r.waypoints.size()];
  const slam::Pose2 pose = sim.TruePose();
  char where[200];
  std::snprintf(
      where, sizeof(where),
      "waypoint %zu of %zu (%.2f, %.2f) at t = %.1f s, robot at (%.2f, %.2f), %.2f m away",
      target_ + 1, r.waypoints.size() * static_cast<std::size_t>(r.laps), w.x, w.y,
      static_cast<double>(now) * 1e-9, pose.x, pose.y, distance_to_target);
  if (now - progress_ns_ > SecondsToNs(r.stuck_after_s)) {
    failure_ = scenario_.file + ": the robot is stuck: no progress toward " + std::string(where) +
               " for " + std::to_string(static_cast<int>(r.stuck_after_s)) +
               " s (route.stuck_after_s)";
  } else if (now > time_limit_ns_) {
    failure_ = scenario_.file + ": the route is not done within its time limit of " +
               std::to_string(static_cast<long long>(time_limit_ns_ / 1'000'000'000)) +
               " s (route.time_limit_s): heading for " + std::string(where);
  }
}

std::int64_t ScenarioRunner::EndNs() const {
  if (scenario_.duration_s > 0.0) return SecondsToNs(scenario_.duration_s);
  if (route_done_) return route_done_ns_ + 1'000'000'000;
  return std::numeric_limits<std::int64_t>::max();
}

void ScenarioRunner::PersonPoseAt(const PersonPath& person, double t_s, double* x, double* y,
                                  double* yaw) {
  // Segments of the path; a looping path closes back to its first point.
  std::vector<Point2> pts = person.path;
  if (!person.pingpong) pts.push_back(pts.front());
  std::vector<double> cumulative(1, 0.0);
  for (std::size_t i = 1; i < pts.size(); ++i) {
    cumulative.push_back(cumulative.back() +
                         std::hypot(pts[i].x - pts[i - 1].x, pts[i].y - pts[i - 1].y));
  }
  const double length = cumulative.back();
  double s = std::max(0.0, t_s - person.start_s) * person.speed;
  bool backwards = false;
  if (length <= 0.0) {
    s = 0.0;
  } else if (person.pingpong) {
    s = std::fmod(s, 2.0 * length);
    if (s > length) {
      s = 2.0 * length - s;
      backwards = true;
    }
  } else {
    s = std::fmod(s, length);
  }
  std::size_t i = 1;
  while (i + 1 < pts.size() && cumulative[i] < s) ++i;
  const double seg = cumulative[i] - cumulative[i - 1];
  const double a = seg > 0.0 ? (s - cumulative[i - 1]) / seg : 0.0;
  *x = pts[i - 1].x + a * (pts[i].x - pts[i - 1].x);
  *y = pts[i - 1].y + a * (pts[i].y - pts[i - 1].y);
  *yaw = std::atan2(pts[i].y - pts[i - 1].y, pts[i].x - pts[i - 1].x) + (backwards ? M_PI : 0.0);
}

void ScenarioRunner::BeforeStep(Simulation* sim) {
  const std::int64_t now = sim->NowNs();
  const double t_s =
      static_cast<double>(now + sim->TimestepNs()) * 1e-9;  // pose for the step's end
  std::string ignored;                                      // bodies were validated
  for (const PersonPath& p : scenario_.people) {
    double x, y, yaw;
    PersonPoseAt(p, t_s, &x, &y, &yaw);
    sim->MoveBody(p.body, x, y, yaw, &ignored);
  }
  for (std::size_t i = 0; i < scenario_.moves.size(); ++i) {
    const BodyMove& m = scenario_.moves[i];
    if (!moved_[i] && now >= SecondsToNs(m.at_s)) {
      moved_[i] = true;
      sim->MoveBody(m.body, m.x, m.y, m.yaw, &ignored);
    }
  }
  if (now >= next_control_ns_) {
    next_control_ns_ += kControlPeriodNs;
    if (route_enabled_ && !route_done_ && failure_.empty()) DriveRoute(sim);
  }
}

// Turn toward the current waypoint, drive forward at the cruise speed scaled down by the heading
// error (turn in place beyond 90 degrees), switch to the next waypoint within the tolerance.
void ScenarioRunner::DriveRoute(Simulation* sim) {
  const Route& r = scenario_.route;
  const std::size_t total = r.waypoints.size() * static_cast<std::size_t>(r.laps);
  const slam::Pose2 pose = sim->TruePose();
  while (target_ < total) {
    const Point2& w = r.waypoints[target_ % r.waypoints.size()];
    if (std::hypot(w.x - pose.x, w.y - pose.y) > r.tolerance) break;
    ++target_;
    ++reached_;
  }
  if (target_ >= total) {
    route_done_ = true;
    route_done_ns_ = sim->NowNs();
    sim->SetBaseVelocity(0.0, 0.0);
    return;
  }
  const Point2& w = r.waypoints[target_ % r.waypoints.size()];
  CheckProgress(*sim, std::hypot(w.x - pose.x, w.y - pose.y));
  if (!failure_.empty()) {
    sim->SetBaseVelocity(0.0, 0.0);
    return;
  }
  const double bearing = std::atan2(w.y - pose.y, w.x - pose.x);
  const double error = slam::NormalizeAngle(bearing - pose.theta);
  const double turn = std::clamp(kHeadingGain * error, -r.max_turn_rate, r.max_turn_rate);
  const double forward = r.speed * std::max(0.0, 1.0 - std::fabs(error) / (0.5 * M_PI));
  sim->SetBaseVelocity(forward, turn);
}

bool ScenarioRunner::FaultActive(SensorFault::Kind kind, std::int64_t t_ns,
                                 const SensorFault** which) const {
  for (const SensorFault& f : scenario_.faults) {
    if (f.kind == kind && t_ns >= SecondsToNs(f.from_s) && t_ns < SecondsToNs(f.to_s)) {
      if (which) *which = &f;
      return true;
    }
  }
  return false;
}

bool ScenarioRunner::CameraDropped(std::int64_t t_ns) const {
  return FaultActive(SensorFault::Kind::kCameraDrop, t_ns, nullptr);
}

bool ScenarioRunner::GyroDropped(std::int64_t t_ns) const {
  return FaultActive(SensorFault::Kind::kGyroDropout, t_ns, nullptr);
}

void ScenarioRunner::EncoderScales(std::int64_t t_ns, double* left, double* right) const {
  *left = 1.0;
  *right = 1.0;
  const SensorFault* f = nullptr;
  if (!FaultActive(SensorFault::Kind::kEncoderSlip, t_ns, &f)) return;
  if (f->wheel == "left" || f->wheel == "both") *left = f->scale;
  if (f->wheel == "right" || f->wheel == "both") *right = f->scale;
}

}  // namespace testbed::sim
