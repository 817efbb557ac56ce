// `testbed map`: maps live from whatever a robot file names (simulation, real robot, recording,
// CARMEN log) with the same loop (hal/mapping_loop.hpp) and writes the trajectory, the map and the
// run's figures, plus the ground truth and the ATE when the backend knows the true poses
// (tools/testbed/mapping_run.hpp).
#include <cstdint>
#include <string>

#include "hal/robot_config.hpp"
#include "tools/testbed/args.hpp"
#include "tools/testbed/commands.hpp"
#include "tools/testbed/mapping_run.hpp"

namespace testbed::cli {

int RunMap(int argc, char** argv) {
  Args args(
      "map",
      "testbed map --robot ROBOT.yaml [--out DIR] [--duration S] [--seed S] [--threads T] "
      "[--set key=value ...]",
      "Maps from the devices the robot file names (robots/*.yaml: simulation, Xtion + Kobuki, the\n"
      "Kobuki emulator, a recording or a CARMEN log) and writes DIR/trajectory.txt (the final\n"
      "best particle's path, `t x y theta` per processed scan), DIR/map.pgm + DIR/map.yaml (ROS\n"
      "map_server), DIR/odometry.txt (the odometry at those scans), the same paths as *.tum (TUM\n"
      "format, for evo), DIR/updates.csv and DIR/metrics.json; when the backend knows the true\n"
      "poses, DIR/groundtruth.{txt,tum}, the ATE and (simulation) the map's precision and recall\n"
      "against the scene's walls and DIR/report.png. --seed seeds the filter and, unless the\n"
      "robot file sets sim.seed, the simulation. Ctrl-C ends the run and still writes everything.");
  args.AddOption("robot", "robot file (robots/*.yaml)", "", true);
  args.AddOption("out", "output folder (created if missing)", "out/map");
  AddMappingRunOptions(&args, "scan.beams=90");
  if (!args.Parse(argc, argv)) return args.exit_code();
  MappingRunRequest request;
  request.command = "map";
  if (!ReadMappingRunOptions(args, &request)) return 2;
  const std::uint64_t seed = request.seed;
  std::string error;
  if (!hal::LoadRobotConfig(args.Get("robot"), args.GetAll("set"), &request.config, &error)) {
    args.PrintError(error);
    return 2;
  }
  SeedSimulation(seed, &request.config, "map");
  request.out = args.Get("out");
  request.title = "testbed map --robot " + args.Get("robot") + " --seed " + std::to_string(seed);
  MappingRunFigures figures;
  return RunMappingAndWrite(request, nullptr, &figures);
}

}  // namespace testbed::cli
