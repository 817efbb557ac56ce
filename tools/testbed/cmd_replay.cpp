// `testbed replay`: the mapping run of `testbed map` (tools/testbed/mapping_run.hpp: the same loop,
// outputs and metrics.json) over a CARMEN log, with the robot a built-in robot file would
// describe: the log's laser scans and odometry, no gyro, the SLAM library's defaults.
#include <string>
#include <vector>

#include "hal/options_text.hpp"
#include "hal/robot_config.hpp"
#include "tools/testbed/args.hpp"
#include "tools/testbed/commands.hpp"
#include "tools/testbed/mapping_run.hpp"
#include "tools/testbed/run_report.hpp"

namespace testbed::cli {
namespace {

// The robot of a CARMEN log; `--set` and the flags below add replay.file and the rest.
constexpr const char* kCarmenRobot =
    "name: carmen-log\n"
    "camera: {backend: replay}\n"
    "base: {backend: replay}\n"
    "gyro: {backend: none}\n"
    "replay: {format: carmen}\n";

}  // namespace

int RunReplay(int argc, char** argv) {
  Args args(
      "replay",
      "testbed replay --log FILE [--out DIR] [--ground-truth FILE] [--particles N] [--seed S] "
      "[--threads T] [--every-scan] [--duration S] [--set key=value ...]",
      "Runs the RBPF SLAM on a CARMEN log (FLASER, ROBOTLASER1; the laser messages' odometry, or\n"
      "ODOM messages interpolated to the scan's stamp, drives the motion model) with the mapping\n"
      "loop and outputs of `testbed map`: DIR/trajectory.txt (the final best particle's path,\n"
      "`t x y theta` per processed scan), DIR/odometry.txt, the same as *.tum, DIR/map.pgm +\n"
      "DIR/map.yaml (ROS map_server), DIR/updates.csv and DIR/metrics.json; with --ground-truth,\n"
      "DIR/groundtruth.{txt,tum} and the ATE. The log is read one message at a time (a pipe or a\n"
      "FIFO works). Ctrl-C ends the run and still writes everything.");
  args.AddOption("log", "CARMEN log to replay", "", true);
  args.AddOption("out", "output folder (created if missing)", "out/replay");
  args.AddOption("ground-truth",
                 "trajectory file (`t x y theta`) of the log's true poses, matched by stamp");
  args.AddOption("particles", "number of particles (overrides --set particles=...)");
  args.AddFlag("every-scan", "process every scan (update_every_scan=true)");
  args.AddOption("flaser-max-range", "metres: FLASER ranges at or above this are no return", "80");
  AddMappingRunOptions(&args, "particles=50");
  if (!args.Parse(argc, argv)) return args.exit_code();
  MappingRunRequest request;
  request.command = "replay";
  if (!ReadMappingRunOptions(args, &request)) return 2;

  // Paths in --set overrides resolve against the working directory, as the user typed them.
  std::vector<std::string> overrides = {"replay.file=" + args.Get("log"),
                                        "replay.flaser_max_range=" + args.Get("flaser-max-range")};
  if (args.Has("ground-truth"))
    overrides.push_back("replay.ground_truth=" + args.Get("ground-truth"));
  for (const std::string& kv : args.GetAll("set")) overrides.push_back(kv);
  std::string error;
  if (!hal::ParseRobotConfig(kCarmenRobot, "testbed replay", overrides, &request.config, &error)) {
    args.PrintError(error);
    return 2;
  }
  slam::RbpfOptions& slam = request.config.slam;
  if (args.Has("particles") && !args.GetInt("particles", &slam.particles)) return 2;
  if (args.Flag("every-scan")) slam.update.every_scan = true;
  if (!hal::ValidateRbpfOptions(slam, &error)) {
    args.PrintError(error);
    return 2;
  }
  request.out = args.Get("out");
  request.title =
      "testbed replay --log " + args.Get("log") + " --seed " + std::to_string(request.seed);
  MappingRunFigures figures;
  const std::string log = args.Get("log");
  // The log, as replay's metrics.json named it before it ran on the one mapping loop.
  const auto extra = [&log](const MappingRunFigures&) {
    return ",\n  \"log\": " + JsonString(log);
  };
  return RunMappingAndWrite(request, extra, &figures);
}

}  // namespace testbed::cli
