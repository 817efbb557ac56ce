// `testbed run SCENARIO`: one simulated scenario mapped end to end (physics, depth, virtual scan,
// RBPF), scored against the simulation's truth, its `expect:` limits checked: the testbed's daily
// job in one command. The robot file (the scenario's `robot:` or --robot) gives the devices and
// the SLAM options; the scenario replaces its sim.scenario.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "hal/robot_config.hpp"
#include "hal/text_number.hpp"
#include "sim/scenario.hpp"
#include "tools/testbed/args.hpp"
#include "tools/testbed/commands.hpp"
#include "tools/testbed/mapping_run.hpp"
#include "tools/testbed/run_report.hpp"

namespace testbed::cli {
namespace {

constexpr int kExpectationFailed = 3;

struct Verdict {
  const char* name;
  double value = 0.0, limit = 0.0;
  bool known = false;  // the run produced the figure
  bool at_most = true;
  bool pass = false;
};

std::vector<Verdict> Judge(const sim::Expectations& e, const MappingRunFigures& f) {
  std::vector<Verdict> v;
  const auto add = [&v](bool has, const char* name, double limit, bool known, double value,
                        bool at_most) {
    if (!has) return;
    Verdict x{name, value, limit, known, at_most, false};
    x.pass = known && (at_most ? value <= limit : value >= limit);
    v.push_back(x);
  };
  add(e.has_ate_rmse_max, "ate_rmse_max_m", e.ate_rmse_max_m, f.scored, f.slam.ate_rmse_m, true);
  add(e.has_final_error_max, "final_error_max_m", e.final_error_max_m, f.scored, f.final_error_m,
      true);
  // Within two cells (slam::MapAccuracyOptions' second tolerance).
  const bool two = f.map_scored && f.map.within.size() > 1;
  const slam::ToleranceAccuracy w = two ? f.map.within[1] : slam::ToleranceAccuracy{};
  add(e.has_map_precision_min, "map_precision_min", e.map_precision_min, two && w.precision_valid,
      w.precision, false);
  add(e.has_map_recall_min, "map_recall_min", e.map_recall_min, two && w.recall_valid, w.recall,
      false);
  std::int64_t far_cells = 0;
  const bool far = FarOccupiedCells(f, &far_cells);
  add(e.has_far_occupied_cells_max, "far_occupied_cells_max", e.far_occupied_cells_max, far,
      static_cast<double>(far_cells), true);
  add(e.has_real_time_factor_min, "real_time_factor_min", e.real_time_factor_min, f.ok,
      f.real_time_factor, false);
  add(e.has_false_loops_max, "false_loops_max", e.false_loops_max, f.loops_scored,
      static_cast<double>(f.false_loops), true);
  add(e.has_true_loops_min, "true_loops_min", e.true_loops_min, f.loops_scored,
      static_cast<double>(f.true_loops), false);
  return v;
}

std::string VerdictsJson(const std::vector<Verdict>& verdicts) {
  std::string json = ",\n  \"expectations\": {";
  bool passed = true;
  for (std::size_t i = 0; i < verdicts.size(); ++i) {
    const Verdict& v = verdicts[i];
    passed = passed && v.pass;
    json += std::string(i ? "," : "") + "\n    " + JsonString(v.name) +
            ": {\"value\": " + (v.known ? hal::FormatDouble(v.value) : "null") +
            ", \"limit\": " + hal::FormatDouble(v.limit) +
            ", \"pass\": " + (v.pass ? "true" : "false") + "}";
  }
  return json + (verdicts.empty() ? "}" : "\n  }") +
         ",\n  \"passed\": " + (passed ? "true" : "false");
}

// s of sensor time the route should take: its length at cruise speed, plus turns and the 1 s the
// scenario runs on after the route is done.
double ExpectedSeconds(const sim::Scenario& s) {
  if (s.duration_s > 0) return s.duration_s;
  return 1.2 * sim::RouteLength(s) / s.route.speed + 1.0;
}

// The robot file with the scenario set as its sim.scenario (and the user's --set); 0, or the exit
// code after printing why not.
int LoadRunRobot(const Args& args, const std::string& scenario_path, const std::string& robot,
                 hal::RobotConfig* config) {
  if (robot.empty()) {
    args.PrintError(scenario_path + " names no robot (key 'robot'): give --robot ROBOT.yaml");
    return 2;
  }
  std::vector<std::string> sets = {
      "sim.scenario=" + std::filesystem::absolute(scenario_path).lexically_normal().string()};
  for (const std::string& s : args.GetAll("set")) {
    if (s.rfind("sim.scenario=", 0) == 0 || s.rfind("sim.scene=", 0) == 0) {
      args.PrintError("--set " + s +
                      ": the scenario is the command's argument (it names the scene)");
      return 2;
    }
    sets.push_back(s);
  }
  std::string error;
  if (!hal::LoadRobotConfig(robot, sets, config, &error)) {
    args.PrintError(error);
    return 2;
  }
  if (config->camera.backend != hal::Backend::kSim) {
    args.PrintError(robot +
                    ": `testbed run` needs the simulated camera (camera.backend: sim); "
                    "use `testbed map` for other backends");
    return 2;
  }
  return 0;
}

// One line per expectation; whether all passed.
bool PrintVerdicts(const std::vector<Verdict>& verdicts) {
  bool passed = true;
  for (const Verdict& v : verdicts) {
    passed = passed && v.pass;
    std::fprintf(stderr, "testbed run: expect %-21s %s %-8s got %-8s %s\n", v.name,
                 v.at_most ? "<=" : ">=", hal::FormatDouble(v.limit).c_str(),
                 v.known ? hal::FormatDouble(std::round(v.value * 1e4) / 1e4).c_str() : "nothing",
                 v.pass ? "pass" : "FAIL");
  }
  return passed;
}

}  // namespace

int RunRun(int argc, char** argv) {
  Args args(
      "run",
      "testbed run SCENARIO.yaml [--robot ROBOT.yaml] [--seed S] [--out DIR] [--duration S] "
      "[--threads T] [--set key=value ...]",
      "Runs a scenario (scenarios/*.yaml) in the simulation, maps it with the robot file's\n"
      "SLAM options (the scenario's `robot:`, or --robot) and writes what `testbed map`\n"
      "writes (trajectory, odometry and ground truth as .txt and .tum, map.pgm/.yaml,\n"
      "updates.csv, metrics.json, report.png), then checks the scenario's `expect:` limits.\n"
      "One --seed drives the simulation and the filter (derived streams). Exit status: 0\n"
      "every expectation passed, 1 the run failed or was interrupted (stuck robot, device or\n"
      "filter error, Ctrl-C; outputs are still written), 2 bad arguments or files, 3 an "
      "expectation failed.");
  args.AddPositional("scenario", "scenario file (scenarios/*.yaml)");
  args.AddOption("robot", "robot file; default: the scenario's `robot:`", "");
  args.AddOption("out", "output folder; default out/run/<scenario>-seed<S>", "");
  AddMappingRunOptions(&args, "sim.errors=harsh");
  if (!args.Parse(argc, argv)) return args.exit_code();
  MappingRunRequest request;
  request.command = "run";
  if (!ReadMappingRunOptions(args, &request)) return 2;
  const std::uint64_t seed = request.seed;
  const std::string scenario_path = args.Positional("scenario");
  sim::Scenario scenario;
  std::string error;
  if (!sim::LoadScenario(scenario_path, &scenario, &error)) {
    args.PrintError(error);
    return 2;
  }
  const std::string robot = args.Has("robot") ? args.Get("robot") : scenario.robot;
  if (const int code = LoadRunRobot(args, scenario_path, robot, &request.config); code != 0)
    return code;
  SeedSimulation(seed, &request.config, "run");
  const std::string stem = std::filesystem::path(scenario_path).stem().string();
  request.out =
      args.Has("out") ? args.Get("out") : "out/run/" + stem + "-seed" + std::to_string(seed);
  request.expected_sensor_s = request.options.duration_s > 0
                                  ? std::min(request.options.duration_s, ExpectedSeconds(scenario))
                                  : ExpectedSeconds(scenario);
  request.title = stem + ", seed " + std::to_string(seed) + ", robot " +
                  std::filesystem::path(robot).filename().string();

  std::vector<Verdict> verdicts;
  const auto extra = [&](const MappingRunFigures& f) {
    verdicts = Judge(scenario.expect, f);
    return ",\n  \"scenario\": " + JsonString(scenario_path) + VerdictsJson(verdicts);
  };
  MappingRunFigures figures;
  const int code = RunMappingAndWrite(request, extra, &figures);
  const bool passed = PrintVerdicts(verdicts);
  if (code != 0) return code;
  if (figures.ended == "interrupted") {  // part of a run: its figures cannot pass or fail it
    std::fprintf(stderr, "testbed run: interrupted: the expectations were not judged\n");
    return 1;
  }
  if (!passed) {
    std::fprintf(stderr, "testbed run: %s: an expectation failed\n", scenario_path.c_str());
    return kExpectationFailed;
  }
  return 0;
}

}  // namespace testbed::cli
