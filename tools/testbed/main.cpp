// `testbed`: the one user-facing program. `testbed --help` lists the subcommands; each has --help.
#include <cstdio>
#include <cstring>

#include "tools/testbed/commands.hpp"

namespace testbed::cli {
namespace {

constexpr Command kCommands[] = {
    {"replay", "run the RBPF SLAM on a CARMEN log; write trajectory, map, metrics", RunReplay},
    {"corrupt", "turn a corrected CARMEN log into a benchmark case (noisy odometry + ground truth)",
     RunCorrupt},
    {"eval",
     "score a trajectory against ground truth (ATE after SE(2) alignment, relative errors, "
     "along-track scale)",
     RunEval},
    {"consistency", "how consistent trajectories are with a log's own scans (no ground truth)",
     RunConsistency},
    {"map", "map live from the devices a robot file names (simulation, real robot, recording)",
     RunMap},
    {"record", "record a robot's sensor streams to a testbed recording", RunRecord},
    {"kobuki-emulator",
     "speak the Kobuki serial protocol on a pseudo-terminal, fed by the simulation",
     RunKobukiEmulator},
#ifdef TESTBED_HAVE_SIM
    {"render", "render what the robot's camera sees in a scene (depth and color PNGs)", RunRender},
    {"simulate", "run a scenario in the simulation headless and write the sensor streams",
     RunSimulate},
    {"run",
     "run a scenario in the simulation, map it, score it against the truth, check its "
     "expectations",
     RunRun},
    {"sweep", "`testbed run` over scenarios x seeds x options, here or as cluster jobs; summary",
     RunSweep},
#endif
};

void PrintUsage(FILE* out) {
  std::fputs(
      "usage: testbed COMMAND [OPTIONS]\n\nA headless testbed for 2D RBPF SLAM on service "
      "robots.\n\n"
      "commands:\n",
      out);
  for (const Command& c : kCommands) std::fprintf(out, "  %-16s %s\n", c.name, c.summary);
  std::fputs("\n`testbed COMMAND --help` describes a command's options.\n", out);
}

}  // namespace
}  // namespace testbed::cli

int main(int argc, char** argv) {
  using namespace testbed::cli;
  if (argc < 2) {
    PrintUsage(stderr);
    return 2;
  }
  if (!std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h") ||
      !std::strcmp(argv[1], "help")) {
    PrintUsage(stdout);
    return 0;
  }
  for (const Command& c : kCommands) {
    if (!std::strcmp(argv[1], c.name)) return c.run(argc - 1, argv + 1);
  }
  std::fprintf(stderr, "testbed: unknown command '%s'\n\n", argv[1]);
  PrintUsage(stderr);
  return 2;
}
