// `testbed map`: maps live from whatever a robot file names (simulation, real robot, recording,
// CARMEN log) with the same loop (hal/mapping_loop.hpp) and writes the trajectory, the map and the
// run's figures, plus the ground truth and the ATE when the backend knows the true poses
// (tools/testbed/mapping_run.hpp).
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
  args.AddOption("duration", "seconds of sensor time to map; 0: until the stream ends", "0");
  args.AddOption("seed", "seed of the filter's and the simulation's random streams", "1");
  args.AddOption("threads", "filter worker threads (results do not depend on it)", "2");
  args.AddRepeated("set",
                   "override: section.key=value for the robot file (scan.beams=90), or a SLAM "
                   "option key=value (particles=50); paths relative to the working directory");
  AddRunSafetyOptions(&args);
  if (!args.Parse(argc, argv)) return args.exit_code();
  MappingRunRequest request;
  if (!ReadRunSafetyOptions(args, &request)) return 2;
  request.command = "map";
  unsigned long long seed = 1;
  if (!args.GetDouble("duration", &request.options.duration_s) || !args.GetUint64("seed", &seed) ||
      !args.GetInt("threads", &request.options.threads))
    return 2;
  request.options.seed = seed;
  request.seed = seed;
  if (!(request.options.duration_s >= 0) || request.options.threads < 1) {
    args.PrintError("--duration must be >= 0 and --threads >= 1");
    return 2;
  }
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
