#include "sim/scenario.hpp"

#include <cmath>

#include "config/yaml_fields.hpp"
#include "hal/file_paths.hpp"
#include "hal/text_number.hpp"

namespace testbed::sim {
namespace {

using config::WhereOf;
using config::YamlFields;

constexpr double kDegToRad = M_PI / 180.0;

// Reads a sequence of numbers of length `n` ([x, y] or [x, y, yaw_deg]) at key path `path`;
// `shape` says what the list holds, for the message.
bool ReadNumbers(const YAML::Node& node, const std::string& file, const std::string& path,
                 const std::string& shape, std::size_t n, double* out, std::string* error) {
  if (!node.IsSequence() || node.size() != n) {
    *error = WhereOf(file, path, node) + ": expected a list of " + std::to_string(n) + " numbers " +
             shape;
    return false;
  }
  for (std::size_t i = 0; i < n; ++i) {
    const std::string text = node[i].IsScalar() ? node[i].Scalar() : std::string();
    if (!hal::ParseFiniteDouble(text, &out[i])) {
      *error = WhereOf(file, config::ItemKey(path, i), node[i]) + ": expected a number, got '" +
               text + "'";
      return false;
    }
  }
  return true;
}

bool ReadPoints(const YAML::Node& node, const std::string& file, const std::string& path,
                std::size_t min_points, std::vector<Point2>* out, std::string* error) {
  if (!node.IsSequence() || node.size() < min_points) {
    *error = WhereOf(file, path, node) + ": expected a list of at least " +
             std::to_string(min_points) + " [x, y] points";
    return false;
  }
  for (std::size_t i = 0; i < node.size(); ++i) {
    double xy[2];
    if (!ReadNumbers(node[i], file, config::ItemKey(path, i), "[x, y]", 2, xy, error)) return false;
    out->push_back({xy[0], xy[1]});
  }
  return true;
}

bool Fail(YamlFields& f, std::string* error) {
  if (f.ok()) return true;
  *error = f.error();
  return false;
}

bool ParseRoute(const YAML::Node& node, const std::string& file, Route* route, std::string* error) {
  YamlFields f(node, file, "route");
  f.PositiveDouble("speed", &route->speed);
  f.PositiveDouble("max_turn_rate", &route->max_turn_rate);
  f.PositiveDouble("tolerance", &route->tolerance);
  f.Int("laps", &route->laps);
  if (f.ok() && route->laps < 1) f.Fail("laps", "must be at least 1");
  f.PositiveDouble("stuck_after_s", &route->stuck_after_s);
  f.NonNegativeDouble("time_limit_s", &route->time_limit_s);
  if (f.ok() && (route->stuck_after_s > kMaxDurationS || route->time_limit_s > kMaxDurationS))
    f.Fail(route->time_limit_s > kMaxDurationS ? "time_limit_s" : "stuck_after_s",
           "must be at most " + std::to_string(static_cast<int>(kMaxDurationS)) + " s");
  const YAML::Node points = f.Node("waypoints", true);
  if (!f.Finish()) return Fail(f, error);
  return ReadPoints(points, file, f.PathOf("waypoints"), 1, &route->waypoints, error);
}

bool ParseExpectations(const YAML::Node& node, const std::string& file, Expectations* e,
                       std::string* error) {
  YamlFields f(node, file, "expect");
  const auto read = [&f](const char* key, bool* has, double* value, double max) {
    if (!f.Has(key)) return;
    f.NonNegativeDouble(key, value);
    *has = true;
    if (f.ok() && *value > max) f.Fail(key, "must be at most " + std::to_string(max));
  };
  const double kHuge = 1e9;
  read("ate_rmse_max_m", &e->has_ate_rmse_max, &e->ate_rmse_max_m, kHuge);
  read("final_error_max_m", &e->has_final_error_max, &e->final_error_max_m, kHuge);
  read("map_precision_min", &e->has_map_precision_min, &e->map_precision_min, 1.0);
  read("map_recall_min", &e->has_map_recall_min, &e->map_recall_min, 1.0);
  read("far_occupied_cells_max", &e->has_far_occupied_cells_max, &e->far_occupied_cells_max, kHuge);
  read("real_time_factor_min", &e->has_real_time_factor_min, &e->real_time_factor_min, kHuge);
  read("false_loops_max", &e->has_false_loops_max, &e->false_loops_max, kHuge);
  read("true_loops_min", &e->has_true_loops_min, &e->true_loops_min, kHuge);
  if (!f.Finish()) return Fail(f, error);
  return true;
}

bool ParsePerson(const YAML::Node& node, const std::string& file, const std::string& path,
                 PersonPath* person, std::string* error) {
  YamlFields f(node, file, path);
  f.String("body", &person->body, true);
  f.PositiveDouble("speed", &person->speed);
  f.NonNegativeDouble("start_s", &person->start_s);
  f.Bool("pingpong", &person->pingpong);
  const YAML::Node points = f.Node("path", true);
  if (!f.Finish()) return Fail(f, error);
  return ReadPoints(points, file, f.PathOf("path"), 2, &person->path, error);
}

bool ParseMove(const YAML::Node& node, const std::string& file, const std::string& path,
               BodyMove* move, std::string* error) {
  YamlFields f(node, file, path);
  f.String("body", &move->body, true);
  f.NonNegativeDouble("at_s", &move->at_s, true);
  const YAML::Node to = f.Node("to", true);
  if (!f.Finish()) return Fail(f, error);
  double v[3];
  if (!ReadNumbers(to, file, f.PathOf("to"), "[x, y, yaw_deg]", 3, v, error)) return false;
  move->x = v[0];
  move->y = v[1];
  move->yaw = v[2] * kDegToRad;
  return true;
}

bool ParseFault(const YAML::Node& node, const std::string& file, const std::string& path,
                SensorFault* fault, std::string* error) {
  YamlFields f(node, file, path);
  std::string type;
  f.String("type", &type, true);
  f.NonNegativeDouble("from_s", &fault->from_s, true);
  f.NonNegativeDouble("to_s", &fault->to_s, true);
  f.String("wheel", &fault->wheel);  // encoder_slip only (checked below)
  f.NonNegativeDouble("scale", &fault->scale);
  if (f.ok() && !(fault->to_s > fault->from_s)) f.Fail("to_s", "must be after from_s");
  if (f.ok()) {
    if (type == "camera_drop") {
      fault->kind = SensorFault::Kind::kCameraDrop;
    } else if (type == "gyro_dropout") {
      fault->kind = SensorFault::Kind::kGyroDropout;
    } else if (type == "encoder_slip") {
      fault->kind = SensorFault::Kind::kEncoderSlip;
      if (!f.Has("scale")) f.Fail("scale", "is required for an encoder_slip fault");
      if (fault->wheel != "left" && fault->wheel != "right" && fault->wheel != "both") {
        f.Fail("wheel", "must be left, right or both, got '" + fault->wheel + "'");
      }
    } else {
      f.Fail("type", "must be camera_drop, encoder_slip or gyro_dropout, got '" + type + "'");
    }
    for (const char* key : {"wheel", "scale"}) {
      if (fault->kind != SensorFault::Kind::kEncoderSlip && f.Has(key)) {
        f.Fail(key, "only applies to an encoder_slip fault");
      }
    }
  }
  f.Finish();
  return Fail(f, error);
}

// A list of mappings at key `what`, each read by parse_one at its path ("faults[2]").
template <typename T, typename ParseOne>
bool ParseList(const YAML::Node& node, const std::string& file, const std::string& what,
               std::vector<T>* out, ParseOne parse_one, std::string* error) {
  if (!node) return true;
  if (!node.IsSequence()) {
    *error = WhereOf(file, what, node) + ": expected a list";
    return false;
  }
  for (std::size_t i = 0; i < node.size(); ++i) {
    T value;
    if (!parse_one(node[i], file, config::ItemKey(what, i), &value, error)) return false;
    out->push_back(value);
  }
  return true;
}

bool ParseScenarioNode(const YAML::Node& root, const std::string& file, const std::string& base_dir,
                       Scenario* out, std::string* error) {
  Scenario s;
  s.file = file;
  YamlFields f(root, file, "");
  f.String("scene", &s.scene, true);
  f.String("profile", &s.profile);
  f.String("robot", &s.robot);
  f.NonNegativeDouble("duration_s", &s.duration_s);
  if (f.ok() && s.duration_s > kMaxDurationS)
    f.Fail("duration_s",
           "must be at most " + std::to_string(static_cast<int>(kMaxDurationS)) + " s (a day)");
  const YAML::Node expect = f.Node("expect");
  const YAML::Node start = f.Node("start");
  const YAML::Node route = f.Node("route");
  const YAML::Node people = f.Node("people");
  const YAML::Node moves = f.Node("moves");
  const YAML::Node faults = f.Node("faults");
  if (!f.Finish()) return Fail(f, error);
  s.scene = hal::ResolvePath(base_dir, s.scene);
  if (!s.profile.empty()) s.profile = hal::ResolvePath(base_dir, s.profile);
  if (!s.robot.empty()) s.robot = hal::ResolvePath(base_dir, s.robot);
  if (expect && !ParseExpectations(expect, file, &s.expect, error)) return false;
  if (start) {
    YamlFields g(start, file, f.PathOf("start"));
    double yaw_deg = 0.0;
    g.Double("x", &s.start_x, true);
    g.Double("y", &s.start_y, true);
    g.Double("yaw_deg", &yaw_deg);
    if (!g.Finish()) return Fail(g, error);
    s.has_start = true;
    s.start_yaw = yaw_deg * kDegToRad;
  }
  if (route && !ParseRoute(route, file, &s.route, error)) return false;
  if (!ParseList(people, file, "people", &s.people, ParsePerson, error) ||
      !ParseList(moves, file, "moves", &s.moves, ParseMove, error) ||
      !ParseList(faults, file, "faults", &s.faults, ParseFault, error)) {
    return false;
  }
  *out = std::move(s);
  return true;
}

}  // namespace

bool ParseScenario(const std::string& text, const std::string& file, const std::string& base_dir,
                   Scenario* out, std::string* error) {
  YAML::Node root;
  return config::ParseYaml(text, file, &root, error) &&
         ParseScenarioNode(root, file, base_dir, out, error);
}

double RouteLength(const Scenario& scenario) {
  const std::vector<Point2>& w = scenario.route.waypoints;
  if (w.empty()) return 0.0;
  // The first lap from the start, then laps - 1 times the lap from the last waypoint round: not a
  // loop over the laps (a 70-byte scenario with `laps: 2147483647` made it run for seconds per
  // waypoint: a timeout of the scenario fuzz target, fuzz/regressions/scenario/).
  const auto lap_from = [&w](Point2 at) {
    double length = 0.0;
    for (const Point2& p : w) {
      length += std::hypot(p.x - at.x, p.y - at.y);
      at = p;
    }
    return length;
  };
  if (scenario.route.laps < 1) return 0.0;
  const double first =
      lap_from(scenario.has_start ? Point2{scenario.start_x, scenario.start_y} : w.front());
  if (scenario.route.laps == 1) return first;
  return first + (scenario.route.laps - 1) * lap_from(w.back());
}

bool LoadScenario(const std::string& path, Scenario* out, std::string* error) {
  // 1 MiB: a scenario is a few kB (an 11.7 MB file took yaml-cpp 1.18 GB).
  YAML::Node root;
  if (!config::LoadYamlFile(path, "scenario", &root, error)) return false;
  return ParseScenarioNode(root, path, hal::ParentDirectory(path), out, error);
}

}  // namespace testbed::sim
